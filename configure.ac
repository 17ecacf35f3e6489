# configure.ac for shellbd: Brownian dynamics of biopolymeric shells.
AC_PREREQ([2.69])
AC_INIT([shellbd], [0.1.0], [], [shellbd])
AC_CONFIG_SRCDIR([src/shellbd.h])
AC_CONFIG_AUX_DIR([build-aux])
AC_CONFIG_MACRO_DIRS([m4])
AC_CONFIG_HEADERS([config.h])
AM_INIT_AUTOMAKE([-Wall -Werror foreign subdir-objects])
AM_SILENT_RULES([yes])

AC_PROG_CC
AS_IF([test "x$ac_cv_prog_cc_c11" = xno],
  [AC_MSG_ERROR([a C11 compiler is required: install build-essential])])
AM_PROG_AR
LT_INIT

# pkg.m4 comes with pkg-config (pkgconf); without it PKG_CHECK_MODULES would
# be left unexpanded in configure.
m4_ifndef([PKG_CHECK_MODULES],
  [m4_fatal([pkg.m4 (PKG_CHECK_MODULES) not found: install pkg-config, then run autoreconf -fi])])
PKG_PROG_PKG_CONFIG
AS_IF([test -z "$PKG_CONFIG"],
  [AC_MSG_ERROR([pkg-config not found: install pkg-config (Debian: apt-get install pkg-config)])])

# The maths library.
LT_LIB_M

# GSL (generators, distributions, linear algebra).
PKG_CHECK_MODULES([GSL], [gsl >= 2.0], [],
  [AC_MSG_ERROR([GSL >= 2.0 not found: install libgsl-dev (Debian: apt-get install libgsl-dev)

$GSL_PKG_ERRORS])])
AC_DEFINE([SHELLBD_HAVE_GSL], [1], [Define to 1 when GSL is available.])

# Random123 (header-only): Philox4x64-10, the counter-based noise of BD runs
# (src/noise.c).
AC_CHECK_HEADER([Random123/philox.h], [],
  [AC_MSG_ERROR([Random123 not found: install librandom123-dev (Debian: apt-get install librandom123-dev)])])

# No contraction of a * b + c into fused multiply-adds: the counter-based
# noise is specified in IEEE-754 operations that another implementation
# (numpy in tests/numpy_noise.sh) repeats bit for bit.
SHELLBD_FP_CFLAGS=
AC_MSG_CHECKING([whether $CC accepts -ffp-contract=off])
shellbd_save_CFLAGS=$CFLAGS
CFLAGS="$CFLAGS -ffp-contract=off -Werror"
AC_COMPILE_IFELSE([AC_LANG_PROGRAM([], [])],
  [SHELLBD_FP_CFLAGS=-ffp-contract=off; AC_MSG_RESULT([yes])],
  [AC_MSG_RESULT([no])])
CFLAGS=$shellbd_save_CFLAGS
AC_SUBST([SHELLBD_FP_CFLAGS])

# SUNDIALS (CVODE, KINSOL, KLU) and SuiteSparse KLU: m4/shellbd_sundials.m4.
SHELLBD_CHECK_SUNDIALS

# SuiteSparse CHOLMOD (the T = 0 solver's LDL^T of positive definite
# systems, src/cholesky.c; its header sits beside klu.h).
shellbd_save_CPPFLAGS=$CPPFLAGS
CPPFLAGS="$SUNDIALS_CPPFLAGS $CPPFLAGS"
AC_CHECK_HEADERS([cholmod.h], [],
  [AC_MSG_ERROR([cholmod.h not found: install libsuitesparse-dev (Debian: apt-get install libsuitesparse-dev)])])
CPPFLAGS=$shellbd_save_CPPFLAGS
AC_SEARCH_LIBS([cholmod_l_start], [cholmod], [],
  [AC_MSG_ERROR([CHOLMOD not found: install libsuitesparse-dev (Debian: apt-get install libsuitesparse-dev)])])

# LAPACK (dense symmetric eigenvalues for the T = 0 stability check; the
# Fortran symbols, so no header).
AC_SEARCH_LIBS([dsyevr_], [lapack], [],
  [AC_MSG_ERROR([LAPACK not found: install liblapack-dev (Debian: apt-get install liblapack-dev)])])

# Check, the unit-test framework of `make check'.
PKG_CHECK_MODULES([CHECK], [check >= 0.10], [],
  [AC_MSG_ERROR([Check >= 0.10 not found: install check (Debian: apt-get install check)

$CHECK_PKG_ERRORS])])
AC_DEFINE([SHELLBD_HAVE_CHECK], [1], [Define to 1 when the Check framework is available.])

# Optional MPI driver for sweeps (shellbd-mpi), OpenMPI from Debian.
AC_ARG_WITH([mpi],
  [AS_HELP_STRING([--with-mpi], [build shellbd-mpi, the MPI sweep driver (needs libopenmpi-dev)])],
  [], [with_mpi=no])
AS_IF([test "x$with_mpi" != xno],
  [PKG_CHECK_MODULES([MPI], [ompi-c], [],
     [AC_MSG_ERROR([--with-mpi: OpenMPI not found: install libopenmpi-dev and openmpi-bin (Debian: apt-get install libopenmpi-dev openmpi-bin)])])
   AC_PATH_PROG([MPIRUN], [mpirun])
   AS_IF([test -z "$MPIRUN"],
     [AC_MSG_ERROR([--with-mpi: mpirun not found: install openmpi-bin])])])
AM_CONDITIONAL([WITH_MPI], [test "x$with_mpi" != xno])

AC_CONFIG_FILES([Makefile shellbd.pc])
AC_OUTPUT

AC_MSG_NOTICE([
  shellbd $PACKAGE_VERSION configured
    prefix:    $prefix
    compiler:  $CC $CFLAGS
    GSL:       $GSL_CFLAGS $GSL_LIBS
    SUNDIALS:  $shellbd_cv_sundials_major.x: $SUNDIALS_CPPFLAGS $SUNDIALS_LDFLAGS $SUNDIALS_LIBS
    Check:     $CHECK_CFLAGS $CHECK_LIBS
])
