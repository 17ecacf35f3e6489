# Makefile.am for shellbd: one non-recursive Makefile for the library, the
# program and the tests, in sections by layer, as the code is layered:
#   library   base < core (the model, Eq. 1-2) < io, build, analysis, tzero
#             < protocol, sweep < tools (validation against other codes)
#   program   the command line on the library (and the MPI sweep driver)
#   tests     unit tests (Check) and shell tests of the program
#   verify    the verification suite (fast tier in make check, full tier in
#             make verify), its report and archive
#   teaching, bench, robustness, dist
# Each group of files is one variable; to add a file, add it to its variable.

ACLOCAL_AMFLAGS = -I m4

AM_CPPFLAGS = -I$(top_srcdir)/src -I$(top_builddir) \
	-D_POSIX_C_SOURCE=200809L -D_DEFAULT_SOURCE \
	$(GSL_CFLAGS) $(SUNDIALS_CPPFLAGS) $(CHECK_CFLAGS)
# SHELLBD_FP_CFLAGS (configure): no fused multiply-adds, so the noise and
# the forces round the same on every machine (docs/model.md).
AM_CFLAGS = -std=c11 -Wall -Wextra $(SHELLBD_FP_CFLAGS)

# ---------------------------------------------------------------- library
# base: status codes, metadata, parsing and output, generators, statistics,
# units and resource limits.
LIB_BASE_SOURCES = \
	src/status.c \
	src/meta.c \
	src/parse.c \
	src/output.c \
	src/rng.c \
	src/noise.c \
	src/stats.c \
	src/units.c \
	src/resources.c \
	src/version.c
# core: the model, the network and Eq. 1 (forces), the presets, Eq. 2
# (the step types and the BD step), one trajectory loop, the observables.
LIB_CORE_SOURCES = \
	src/network.c \
	src/neighbours.c \
	src/forces.c \
	src/forces_merged.c \
	src/stability.c \
	src/preset.c \
	src/integrator.c \
	src/integrator_euler.c \
	src/bd.c \
	src/trajectory.c \
	src/observe.c
# io: the network file, tables and curves.
LIB_IO_SOURCES = \
	src/network_io.c \
	src/table.c \
	src/curves.c
# build: the shell (Methods) and the nucleus.
LIB_BUILD_SOURCES = \
	src/build.c \
	src/polymer.c
# analysis: the Eq. 3 fit, the line scan, buckling.
LIB_ANALYSIS_SOURCES = \
	src/fit.c \
	src/linescan.c \
	src/buckling.c
# tzero: the Hessian and the T = 0 solver (docs/zerot.md).
LIB_TZERO_SOURCES = \
	src/hessian.c \
	src/cholesky.c \
	src/zerot/params.c \
	src/zerot/workspace.c \
	src/zerot/gauge.c \
	src/zerot/sparse.c \
	src/zerot/linsol.c \
	src/zerot/flow.c \
	src/zerot/newton.c \
	src/zerot/inertia.c \
	src/zerot/spectrum.c \
	src/zerot/minimize.c \
	src/zerot/drivers.c
# protocol, sweep: the Methods' stages for one shell, the study over many.
LIB_RUN_SOURCES = \
	src/protocol.c \
	src/sweep.c
# tools: exports to other codes, the comparison of results, the
# validation ladder (docs/validating.md).
LIB_TOOLS_SOURCES = \
	src/export.c \
	src/compare.c \
	src/validate.c
LIB_SOURCES = $(LIB_BASE_SOURCES) $(LIB_CORE_SOURCES) $(LIB_IO_SOURCES) \
	$(LIB_BUILD_SOURCES) $(LIB_ANALYSIS_SOURCES) $(LIB_TZERO_SOURCES) \
	$(LIB_RUN_SOURCES) $(LIB_TOOLS_SOURCES)

# Headers of the library's sources that are not installed.
LIB_PRIVATE_HEADER_FILES = \
	src/sundials_compat.h \
	src/cholesky.h \
	src/pair.h \
	src/forces_internal.h \
	src/forces_merged.h \
	src/zerot/zerot_private.h

# Installed as $(includedir)/shellbd/NAME.h, in the layers' order.
PUBLIC_HEADER_FILES = \
	src/shellbd/status.h \
	src/shellbd/meta.h \
	src/shellbd/parse.h \
	src/shellbd/output.h \
	src/shellbd/rng.h \
	src/shellbd/noise.h \
	src/shellbd/streams.h \
	src/shellbd/stats.h \
	src/shellbd/units.h \
	src/shellbd/resources.h \
	src/shellbd/version.h \
	src/shellbd/network.h \
	src/shellbd/neighbours.h \
	src/shellbd/forces.h \
	src/shellbd/stability.h \
	src/shellbd/preset.h \
	src/shellbd/integrator.h \
	src/shellbd/bd.h \
	src/shellbd/trajectory.h \
	src/shellbd/observe.h \
	src/shellbd/table.h \
	src/shellbd/curves.h \
	src/shellbd/build.h \
	src/shellbd/polymer.h \
	src/shellbd/fit.h \
	src/shellbd/linescan.h \
	src/shellbd/buckling.h \
	src/shellbd/hessian.h \
	src/shellbd/zerot.h \
	src/shellbd/protocol.h \
	src/shellbd/sweep.h \
	src/shellbd/export.h \
	src/shellbd/compare.h \
	src/shellbd/validate.h

lib_LTLIBRARIES = libshellbd.la
libshellbd_la_SOURCES = $(LIB_SOURCES) $(LIB_PRIVATE_HEADER_FILES)
libshellbd_la_LIBADD = $(GSL_LIBS) $(SUNDIALS_LDFLAGS) $(SUNDIALS_LIBS) $(LIBM)
libshellbd_la_LDFLAGS = -version-info 0:0:0 -no-undefined $(SUNDIALS_RPATH)

include_HEADERS = src/shellbd.h
shellbdincludedir = $(includedir)/shellbd
shellbdinclude_HEADERS = $(PUBLIC_HEADER_FILES)

pkgconfigdir = $(libdir)/pkgconfig
pkgconfig_DATA = shellbd.pc

# ---------------------------------------------------------------- program
# Every CLI source but main.c (shared with the MPI driver).
CLI_SOURCES = \
	src/cli/common.c \
	src/cli/common.h \
	src/cli/validate.c \
	src/cli/validate.h \
	src/cli/cmd_build.c \
	src/cli/cmd_info.c \
	src/cli/cmd_run.c \
	src/cli/cmd_sweep.c \
	src/cli/cmd_solve.c \
	src/cli/cmd_relax.c \
	src/cli/cmd_demo.c \
	src/cli/cmd_fit.c \
	src/cli/cmd_scaling.c \
	src/cli/cmd_units.c \
	src/cli/cmd_linescan.c \
	src/cli/cmd_buckling.c \
	src/cli/cmd_plot.c \
	src/cli/cmd_export.c \
	src/cli/cmd_import.c \
	src/cli/cmd_compare.c \
	src/cli/cmd_reference.c \
	src/cli/cmd_validate.c

bin_PROGRAMS = shellbd
shellbd_SOURCES = src/cli/main.c $(CLI_SOURCES)
shellbd_LDADD = libshellbd.la $(GSL_LIBS) $(LIBM)

# The MPI sweep driver: its own main() on the library and on the two CLI
# files that give it the sweep's command line (options, messages, exit
# statuses, the work directory and the merge), no other subcommand.
MPI_CLI_SOURCES = src/cli/common.c src/cli/common.h src/cli/cmd_sweep.c
if WITH_MPI
bin_PROGRAMS += shellbd-mpi
shellbd_mpi_SOURCES = src/mpi/shellbd_mpi.c $(MPI_CLI_SOURCES)
shellbd_mpi_CFLAGS = $(AM_CFLAGS) $(MPI_CFLAGS)
shellbd_mpi_LDADD = libshellbd.la $(MPI_LIBS) $(GSL_LIBS) $(LIBM)
SHELLBD_MPI_PROGRAM = $(abs_top_builddir)/shellbd-mpi
endif

# ---------------------------------------------------------------- tests
# Check unit tests: tests/NAME.c is the one source of the program tests/NAME,
# by layer: base, core, io and build, analysis, tzero, protocol, tools, and
# the replay of the fuzz targets' regressions (robustness, below).
CHECK_TESTS = \
	tests/check_util \
	tests/check_network \
	tests/check_forces \
	tests/check_forces_merged \
	tests/check_neighbours \
	tests/check_stability \
	tests/check_bd \
	tests/check_trajectory \
	tests/check_observe \
	tests/check_preset \
	tests/check_build \
	tests/check_polymer \
	tests/check_fit \
	tests/check_linescan \
	tests/check_units \
	tests/check_buckling \
	tests/check_hessian \
	tests/check_zerot \
	tests/check_protocol \
	tests/check_export \
	tests/check_verdict \
	tests/check_fuzz_regressions

# Shell tests, run with $(SHELL) against the built ./shellbd: the command
# line, sweeps and the archive, fault injection, the T = 0 curve, other
# codes and implementations (the LAMMPS cross-check and the numpy ones
# SKIP, exit 77, without lmp or a Python with numpy), the validation ladder,
# the verdict rules and the report; the verification groups and the
# teaching tests are added in their sections.
SHELL_TESTS = \
	tests/cli_errors.sh \
	tests/cli_analysis.sh \
	tests/sweep_invariance.sh \
	tests/archive_fingerprint.sh \
	tests/io_faults.sh \
	tests/numeric_faults.sh \
	verify/zerot_curve.sh \
	tests/reference_check.sh \
	tests/lammps_crosscheck.sh \
	tests/numpy_noise.sh \
	tests/validate_check.sh \
	tests/validate_numpy.sh \
	tests/verdict_rules.sh \
	tests/report_findings.sh \
	tests/claims_analysis.sh \
	tests/paper_t0_resume.sh
# sourced by cli_errors.sh and cli_analysis.sh
SHELL_TEST_SOURCED = tests/lib.sh
# the Python halves of numpy_noise.sh and validate_numpy.sh
NUMPY_TEST_FILES = tests/numpy_noise.py tests/validate_numpy.py

TEST_HEADER_FILES = tests/testutil.h tests/shellutil.h

check_PROGRAMS = $(CHECK_TESTS)
noinst_HEADERS = $(TEST_HEADER_FILES)
# The default for every program without its own _LDADD: the Check tests.
LDADD = libshellbd.la $(CHECK_LIBS) $(GSL_LIBS) $(LIBM)

TESTS = $(CHECK_TESTS) $(SHELL_TESTS)
TEST_EXTENSIONS = .sh
SH_LOG_COMPILER = $(SHELL)
AM_TESTS_ENVIRONMENT = \
	SHELLBD='$(abs_top_builddir)/shellbd'; export SHELLBD; \
	SHELLBD_MPI='$(SHELLBD_MPI_PROGRAM)'; export SHELLBD_MPI; \
	srcdir='$(srcdir)'; export srcdir; \
	abs_top_srcdir='$(abs_top_srcdir)'; export abs_top_srcdir; \
	abs_top_builddir='$(abs_top_builddir)'; export abs_top_builddir;

# After the test harness: echo each Check binary's summary line from its log,
# and each shell test's closing "N passed, M failed" line (a shell test
# without one counts as one case), then the total over all of them.
check-local: check-TESTS
	@echo "Check summaries:"; \
	passed=0; failed=0; \
	for t in $(CHECK_TESTS); do \
	  line=`grep -E '[0-9]+%: Checks: [0-9]+' "$$t.log" 2>/dev/null | tail -n 1`; \
	  if test -z "$$line"; then \
	    echo "  $$t: no Check summary in $$t.log"; failed=`expr $$failed + 1`; \
	    continue; \
	  fi; \
	  echo "  $$t: $$line"; \
	  set `echo "$$line" | $(AWK) '{ for (i = 1; i < NF; i++) { \
	    if ($$i == "Checks:") c = $$(i + 1); \
	    if ($$i == "Failures:") f = $$(i + 1); \
	    if ($$i == "Errors:") e = $$(i + 1) } \
	    gsub(/,/, "", c); gsub(/,/, "", f); gsub(/,/, "", e); \
	    print c - f - e, f + e }'`; \
	  passed=`expr $$passed + $$1`; failed=`expr $$failed + $$2`; \
	done; \
	for t in $(SHELL_TESTS) $(VERIFY_TESTS); do \
	  b=`echo "$$t" | sed 's/\.sh$$//'`; \
	  line=`grep -E '^[0-9]+ passed, [0-9]+ failed' "$$b.log" 2>/dev/null | tail -n 1`; \
	  if test -n "$$line"; then \
	    echo "  $$t: $$line"; \
	    set `echo "$$line" | $(AWK) '{ print $$1 + 0, $$3 + 0 }'`; \
	    passed=`expr $$passed + $$1`; failed=`expr $$failed + $$2`; \
	  elif grep -q '^:test-result: PASS' "$$b.trs" 2>/dev/null; then \
	    passed=`expr $$passed + 1`; \
	  else \
	    failed=`expr $$failed + 1`; \
	  fi; \
	done; \
	echo "total: $$passed passed, $$failed failed"; \
	test $$failed -eq 0

# ---------------------------------------------------------------- verification
# The verification suite (verify/README.md, docs/verification.md).
# VERIFY_TESTS: C programs verify/NAME.c on verify/verify.c;
# VERIFY_SHELL_TESTS: sh scripts on verify/lib.sh.  Each is one group of checks
# with a fast tier (run by `make check`) and a full tier (`make verify`,
# SHELLBD_VERIFY_TIER=full).  Every run leaves NAME.tsv in
# verify-results/<tier>/; `make verify-report` turns the newest tier present
# into docs/verification.md.  The groups: the T = 0 solver against two other
# methods, Euler-Maruyama's exact moments and weak order, the forces against
# finite differences, the nucleus at T = 0, the T = 0 limit and quench of BD,
# the paper's empty-shell claims at T = 0 over radii and shells (paper_t0,
# resumable: one result per task), Fig. 4 B at T = 0 over several nuclei
# (nucleus_compare, resumable); the sh groups: units, the T = 0 limit, the
# paper's claims by BD, textbook time, Fig. 4 B-D by BD (nucleus_fig4, fast
# tier ~2.5 CPU minutes), Fig. 2 C at T = 0 and at kT = 0 ... 1 (buckling_t0,
# buckling_kt, fast tier ~4 CPU minutes).
# (VERIFY_SHELL_TESTS: a name ending in _SCRIPTS is an automake primary.)
VERIFY_TESTS = verify/zerot_crosscheck verify/em_exact verify/weak_order \
	verify/forces_fd verify/nucleus_t0 verify/tzero_quench verify/paper_t0 \
	verify/nucleus_compare
VERIFY_SHELL_TESTS = verify/units.sh verify/tzero_limit.sh \
	verify/paper_claims.sh verify/textbook_time.sh verify/nucleus_fig4.sh \
	verify/buckling_t0.sh verify/buckling_kt.sh
VERIFY_COMMON = verify/verify.c verify/verify.h
# the work directory of a resumable group (plan.txt, result files)
VERIFY_WORKDIR = verify/workdir.c verify/workdir.h
# The verdict rule of a claim of the paper, in C and in sh, on one table.
tests_check_verdict_SOURCES = tests/check_verdict.c $(VERIFY_COMMON)
check_PROGRAMS += $(VERIFY_TESTS)
TESTS += $(VERIFY_TESTS)
verify_zerot_crosscheck_SOURCES = verify/zerot_crosscheck.c $(VERIFY_COMMON)
verify_zerot_crosscheck_LDADD = libshellbd.la $(GSL_LIBS) $(LIBM)
verify_em_exact_SOURCES = verify/em_exact.c $(VERIFY_COMMON)
verify_em_exact_LDADD = libshellbd.la $(GSL_LIBS) $(LIBM)
# the second scheme of the weak-order check is the Heun example's step type
verify_weak_order_SOURCES = verify/weak_order.c docs/examples/heun.c \
	$(VERIFY_COMMON)
verify_weak_order_CPPFLAGS = $(AM_CPPFLAGS) -DSHELLBD_EXAMPLE_NO_MAIN
verify_weak_order_LDADD = libshellbd.la $(GSL_LIBS) $(LIBM)
verify_forces_fd_SOURCES = verify/forces_fd.c $(VERIFY_COMMON)
verify_forces_fd_LDADD = libshellbd.la $(GSL_LIBS) $(LIBM)
verify_nucleus_t0_SOURCES = verify/nucleus_t0.c $(VERIFY_COMMON)
verify_nucleus_t0_LDADD = libshellbd.la $(GSL_LIBS) $(LIBM)
verify_tzero_quench_SOURCES = verify/tzero_quench.c $(VERIFY_COMMON)
verify_tzero_quench_LDADD = libshellbd.la $(GSL_LIBS) $(LIBM)
verify_paper_t0_SOURCES = verify/paper_t0.c $(VERIFY_WORKDIR) $(VERIFY_COMMON)
verify_paper_t0_LDADD = libshellbd.la $(GSL_LIBS) $(LIBM)
verify_nucleus_compare_SOURCES = verify/nucleus_compare.c $(VERIFY_WORKDIR) \
	$(VERIFY_COMMON)
verify_nucleus_compare_LDADD = libshellbd.la $(GSL_LIBS) $(LIBM)
SHELL_TESTS += $(VERIFY_SHELL_TESTS)
AM_TESTS_ENVIRONMENT += \
	SHELLBD_VERIFY_TIER=fast; export SHELLBD_VERIFY_TIER; \
	SHELLBD_VERIFY_DIR='$(abs_top_builddir)/verify-results/fast'; \
	export SHELLBD_VERIFY_DIR; \
	$(MKDIR_P) "$$SHELLBD_VERIFY_DIR" || exit 1;

# make verify [VERIFY_JOBS=2] [VERIFY_ONLY='verify/units.sh ...']: the full
# tier, one check group after another, each logged to
# verify-results/full/NAME.log.  A group whose NAME.tsv exists is done and
# skipped (VERIFY_FORCE=1 reruns it); the sweeps of a stopped group resume
# from verify-results/full/work, which is first given what the partial
# archive verify/results/full/partial/NAME holds (verify/partial.sh).  Exit
# status 1 when a correctness check failed.  VERIFY_MPIRUN='mpirun -np 64'
# (or 'srun -n 64') runs each group's sweeps across that many ranks with
# shellbd-mpi (configure --with-mpi) instead of VERIFY_JOBS processes.
VERIFY_JOBS = 2
VERIFY_MPIRUN =
VERIFY_ONLY = $(VERIFY_TESTS) $(VERIFY_SHELL_TESTS)
VERIFY_PARTIAL = $(srcdir)/verify/results/full/partial
verify: all $(VERIFY_TESTS)
	@dir='$(abs_top_builddir)/verify-results/full'; \
	sweep=''; \
	if test -n '$(VERIFY_MPIRUN)'; then \
	  mpi='$(SHELLBD_MPI_PROGRAM)'; \
	  if test -z "$$mpi" || test ! -x "$$mpi"; then \
	    echo "make verify: VERIFY_MPIRUN needs shellbd-mpi: ./configure --with-mpi, then make" >&2; \
	    exit 2; \
	  fi; \
	  sweep="$(VERIFY_MPIRUN) $$mpi sweep"; \
	  echo "== sweeps by: $$sweep"; \
	fi; \
	$(MKDIR_P) "$$dir/work" || exit 1; \
	status=0; \
	for t in $(VERIFY_ONLY); do \
	  name=`basename "$$t" .sh`; \
	  if test -f "$$dir/$$name.tsv" && test "$(VERIFY_FORCE)" != 1; then \
	    echo "== $$name: done (verify-results/full/$$name.tsv)"; continue; \
	  fi; \
	  case $$t in *.sh) run="$(SHELL) $(srcdir)/$$t" ;; *) run="./$$t" ;; esac; \
	  echo "== $$name: running (log: verify-results/full/$$name.log)"; \
	  $(SHELL) $(srcdir)/verify/partial.sh restore "$$dir/work" "$$name" \
	    '$(VERIFY_PARTIAL)' '$(abs_top_builddir)/shellbd' || exit 1; \
	  start=`date +%s`; \
	  SHELLBD='$(abs_top_builddir)/shellbd' srcdir='$(srcdir)' \
	  SHELLBD_VERIFY_TIER=full SHELLBD_VERIFY_DIR="$$dir" \
	  SHELLBD_VERIFY_WORK="$$dir/work" SHELLBD_VERIFY_JOBS='$(VERIFY_JOBS)' \
	  SHELLBD_VERIFY_SWEEP="$$sweep" \
	    $$run > "$$dir/$$name.log" 2>&1 || status=1; \
	  echo "   `tail -n 1 "$$dir/$$name.log"` (`expr \`date +%s\` - $$start` s)"; \
	done; \
	exit $$status

# docs/verification.md from the newest results: for each group its full
# tier (this build's, else the archive verify/results/full/), else the fast
# tier of the last `make check`.
verify-report: shellbd$(EXEEXT)
	srcdir='$(srcdir)' SHELLBD='$(abs_top_builddir)/shellbd' \
	  $(SHELL) $(srcdir)/verify/report.sh \
	  '$(abs_top_builddir)/verify-results' \
	  '$(VERIFY_TESTS) $(VERIFY_SHELL_TESTS) tests/sweep_invariance.sh' \
	  '$(srcdir)/docs/figures/verification' \
	  > '$(srcdir)/docs/verification.md.tmp' \
	  || { rm -f '$(srcdir)/docs/verification.md.tmp'; exit 1; }
	mv '$(srcdir)/docs/verification.md.tmp' '$(srcdir)/docs/verification.md'

# make verify-archive: keep the full-tier results of this build in the
# source tree (verify/results/full/, committed), where verify-report finds
# them for a group whose full tier a later build has not run; and, of a
# group not finished, the finished part of its sweeps
# (verify/results/full/partial/NAME, verify/partial.sh), from which a later
# make verify goes on.  A finished group's partial archive is dropped.  The
# archive is keyed by the fingerprint of ./shellbd as it is (partial.sh),
# the program that made the results: verify-archive does not rebuild it.
verify-archive:
	@$(MKDIR_P) '$(srcdir)/verify/results/full' || exit 1; \
	for f in verify-results/full/*.tsv; do \
	  test -f "$$f" || continue; \
	  to='$(srcdir)/verify/results/full/'`basename "$$f"`; \
	  cp "$$f" "$$to.tmp" && mv "$$to.tmp" "$$to" || { rm -f "$$to.tmp"; exit 1; }; \
	  echo "kept $$f"; \
	done; \
	test -d verify-results/full/work || exit 0; \
	for t in $(VERIFY_TESTS) $(VERIFY_SHELL_TESTS); do \
	  name=`basename "$$t" .sh`; \
	  if test -f "verify-results/full/$$name.tsv"; then \
	    $(SHELL) $(srcdir)/verify/partial.sh drop "$$name" '$(VERIFY_PARTIAL)' || exit 1; \
	  else \
	    $(SHELL) $(srcdir)/verify/partial.sh save verify-results/full/work "$$name" \
	      '$(VERIFY_PARTIAL)' '$(abs_top_builddir)/shellbd' || exit 1; \
	  fi; \
	done

clean-local: clean-verify
clean-verify:
	rm -rf verify-results
.PHONY: verify verify-report verify-archive clean-verify

# ---------------------------------------------------------------- teaching
# The tutorial, the manual page and the example programs.
# tests/tutorial.sh runs every ```sh block of docs/tutorial.md;
# tests/man_check.sh regenerates man/shellbd.1 from the built program's help
# texts with man/mkman.sh and compares it with the committed page (the page
# is installed as is: the generator is not needed to install);
# tests/examples.sh runs the programs of docs/examples/ and compares their
# output with docs/examples/NAME.out.  The programs are built as
# tests/example_NAME, so that no executable lands in docs/, which dist-hook
# copies whole.
dist_man_MANS = man/shellbd.1
TEACHING_EXAMPLES = tests/example_degree_histogram tests/example_trajectory \
	tests/example_zero_t tests/example_fit_eq3 tests/example_heun
check_PROGRAMS += $(TEACHING_EXAMPLES)
tests_example_degree_histogram_SOURCES = docs/examples/degree_histogram.c
tests_example_degree_histogram_LDADD = libshellbd.la $(GSL_LIBS) $(LIBM)
tests_example_trajectory_SOURCES = docs/examples/trajectory.c
tests_example_trajectory_LDADD = libshellbd.la $(GSL_LIBS) $(LIBM)
tests_example_zero_t_SOURCES = docs/examples/zero_t.c
tests_example_zero_t_LDADD = libshellbd.la $(GSL_LIBS) $(LIBM)
tests_example_fit_eq3_SOURCES = docs/examples/fit_eq3.c
tests_example_fit_eq3_LDADD = libshellbd.la $(GSL_LIBS) $(LIBM)
tests_example_heun_SOURCES = docs/examples/heun.c
tests_example_heun_LDADD = libshellbd.la $(GSL_LIBS) $(LIBM)
SHELL_TESTS += tests/tutorial.sh tests/man_check.sh tests/examples.sh

# make man-update: rewrite man/shellbd.1 from the help texts of ./shellbd
# (after changing a help text; tests/man_check.sh fails until then).
man-update: shellbd$(EXEEXT)
	$(SHELL) $(srcdir)/man/mkman.sh ./shellbd$(EXEEXT) > man-update.tmp
	mv man-update.tmp $(srcdir)/man/shellbd.1
.PHONY: man-update

# ---------------------------------------------------------------- bench
# Benchmarks (docs/performance.md), built and run only by
# `make bench`, never by `make check`.  Add a program to BENCHMARKS (and
# its _SOURCES); `make bench` runs each in turn with $(BENCH_FLAGS), in the
# build directory, where each writes its CSV.
BENCHMARKS = bench/bench_bd
EXTRA_PROGRAMS = $(BENCHMARKS)
bench_bench_bd_SOURCES = bench/bench_bd.c
bench_bench_bd_LDADD = libshellbd.la $(GSL_LIBS) $(LIBM)
# the T = 0 solver against Euler relaxation; the T = 0 curve and k1 at the
# paper's density
BENCHMARKS += bench/bench_zerot bench/bench_zerot_curve
bench_bench_zerot_SOURCES = bench/bench_zerot.c
bench_bench_zerot_LDADD = libshellbd.la $(GSL_LIBS) $(LIBM)
bench_bench_zerot_curve_SOURCES = bench/bench_zerot_curve.c
bench_bench_zerot_curve_LDADD = libshellbd.la $(GSL_LIBS) $(LIBM)
BENCH_FLAGS =
# EXTRA_PROGRAMS are not cleaned by default; the CSVs the benchmarks write.
CLEANFILES = $(BENCHMARKS) bench_*.csv

bench: $(BENCHMARKS)
	@for b in $(BENCHMARKS); do \
	  echo "== $$b"; \
	  ./$$b $(BENCH_FLAGS) || exit 1; \
	done
.PHONY: bench

# ---------------------------------------------------------------- robustness
# Memory limits, the Euler stability bound, fuzzing, sanitizers, valgrind
# and fault injection: docs/robustness.md.
# One libFuzzer target per parser, fuzz/fuzz_<name>.c.  `make check` replays
# their seed corpora and every input that once crashed or hung them
# (tests/fuzz-regressions/<name>/) with tests/check_fuzz_regressions.
FUZZ_TARGETS = network table curves meta numbers linescan checkpoint plan \
	manifest
tests_check_fuzz_regressions_SOURCES = tests/check_fuzz_regressions.c \
	fuzz/fuzz.h fuzz/fuzz_common.c fuzz/fuzz_network.c fuzz/fuzz_table.c \
	fuzz/fuzz_curves.c fuzz/fuzz_meta.c fuzz/fuzz_numbers.c \
	fuzz/fuzz_linescan.c fuzz/fuzz_checkpoint.c fuzz/checkpoint_run.h \
	fuzz/fuzz_plan.c \
	fuzz/fuzz_manifest.c
tests_check_fuzz_regressions_CPPFLAGS = $(AM_CPPFLAGS) -I$(top_srcdir)/fuzz

# make fuzz-smoke [FUZZ_SECONDS=60] [FUZZ_JOBS=1] [FUZZ_CC=clang]: every
# target for FUZZ_SECONDS on its corpus, FUZZ_JOBS at a time (fuzz/run.sh;
# not part of `make check`).
FUZZ_CC = clang
FUZZ_SECONDS = 60
FUZZ_JOBS = 1
fuzz-smoke:
	FUZZ_CC='$(FUZZ_CC)' FUZZ_SECONDS='$(FUZZ_SECONDS)' FUZZ_JOBS='$(FUZZ_JOBS)' \
	FUZZ_CPPFLAGS='$(DEFS) $(DEFAULT_INCLUDES) $(AM_CPPFLAGS) $(CPPFLAGS) -I$(top_srcdir)/fuzz' \
	FUZZ_LIBS='$(GSL_LIBS) $(SUNDIALS_LDFLAGS) $(SUNDIALS_LIBS) $(LIBS) $(LIBM)' \
	FUZZ_LIB_SOURCES='$(LIB_SOURCES)' \
	FUZZ_TARGETS='$(FUZZ_TARGETS)' srcdir='$(srcdir)' \
	$(SHELL) $(srcdir)/fuzz/run.sh
fuzz-clean:
	rm -rf fuzz-out

# make check-valgrind: the command-line smoke tests under memcheck
# (tests/valgrind.sh; --leak-check=full --error-exitcode=1).
VALGRIND = valgrind
check-valgrind: all
	SHELLBD='$(abs_top_builddir)/shellbd' LIBTOOL='$(LIBTOOL)' \
	VALGRIND='$(VALGRIND)' srcdir='$(srcdir)' \
	$(SHELL) $(srcdir)/tests/valgrind.sh

# make check-programs: the Check unit tests and the verification programs
# (fast tier) of `make check`, without its shell tests; what .ci/run runs
# under ASan + UBSan (tests/sanitize.sh --programs).
check-programs: all
	$(MAKE) $(AM_MAKEFLAGS) check-TESTS TESTS='$(CHECK_TESTS) $(VERIFY_TESTS)'

.PHONY: fuzz-smoke fuzz-clean check-valgrind check-programs

# ---------------------------------------------------------------- dist
EXTRA_DIST = \
	src/mpi/shellbd_mpi.c \
	README.md \
	LICENSE \
	quickstart \
	.ci/run \
	m4/shellbd_sundials.m4 \
	$(SHELL_TESTS) \
	$(SHELL_TEST_SOURCED) \
	$(NUMPY_TEST_FILES) \
	fuzz/run.sh \
	fuzz/corpus \
	tests/fuzz-regressions \
	tests/sanitize.sh \
	tests/valgrind.sh \
	man/mkman.sh \
	verify/nucleus_fig4.sh \
	verify/buckling_t0.sh \
	verify/buckling_kt.sh

# Whole directories of documents and scripts, when present in the tree.
DIST_DIRS = docs bench verify
dist-hook:
	@for d in $(DIST_DIRS); do \
	  if test -d "$(srcdir)/$$d"; then \
	    cp -R "$(srcdir)/$$d" "$(distdir)/" || exit 1; \
	    chmod -R u+w "$(distdir)/$$d" || exit 1; \
	    find "$(distdir)/$$d" \( -name '*.o' -o -name '*.pyc' \
	      -o -name '__pycache__' -o -name '.deps' -o -name '.libs' \
	      -o -name '*.log' -o -name '*.trs' -o -name '.dirstamp' \) \
	      -prune -exec rm -rf {} + ; \
	  fi; \
	done
	@for p in $(VERIFY_TESTS) $(BENCHMARKS); do \
	  rm -f "$(distdir)/$$p"; \
	done
