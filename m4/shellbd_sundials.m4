# serial 1

# shellbd_sundials.m4: find SUNDIALS (CVODE, KINSOL, serial N_Vector, sparse
# SUNMatrix, KLU SUNLinearSolver) and SuiteSparse's KLU.  Debian ships no
# pkg-config file for SUNDIALS, so this uses plain header and library checks.
# Works with SUNDIALS 6.x and 7.x (7.x adds libsundials_core).
#
# SHELLBD_CHECK_SUNDIALS
#   --with-sundials=PREFIX adds -IPREFIX/include and -LPREFIX/lib (lib64).
#   AC_SUBSTs SUNDIALS_CPPFLAGS, SUNDIALS_LDFLAGS, SUNDIALS_LIBS and
#   SUNDIALS_RPATH (libtool's -R for a --with-sundials prefix); defines
#   SHELLBD_HAVE_SUNDIALS, SHELLBD_HAVE_SUNDIALS_CORE (7.x),
#   SHELLBD_HAVE_KLU, SHELLBD_SUNDIALS_VERSION_MAJOR.  Any missing piece stops
#   configure with the Debian package to install.

# _SHELLBD_SUNDIALS_LIB(FUNCTION, LIBRARY): a required SUNDIALS library.
AC_DEFUN([_SHELLBD_SUNDIALS_LIB],
  [AC_SEARCH_LIBS([$1], [$2], [],
     [AC_MSG_ERROR([$1 not found in lib$2: install libsundials-dev (Debian: apt-get install libsundials-dev) or pass --with-sundials=PREFIX])])])
# _SHELLBD_SUNDIALS_HEADER(HEADER): a required SUNDIALS header.
AC_DEFUN([_SHELLBD_SUNDIALS_HEADER],
  [AC_CHECK_HEADERS([$1], [],
     [AC_MSG_ERROR([$1 not found or not usable: install libsundials-dev (Debian: apt-get install libsundials-dev) or pass --with-sundials=PREFIX])])])

AC_DEFUN([SHELLBD_CHECK_SUNDIALS], [
AC_ARG_WITH([sundials],
  [AS_HELP_STRING([--with-sundials=PREFIX],
    [SUNDIALS installation prefix (headers in PREFIX/include, libraries in
     PREFIX/lib) @<:@default: the compiler's search paths@:>@])],
  [], [with_sundials=check])

SUNDIALS_CPPFLAGS=
SUNDIALS_LDFLAGS=
SUNDIALS_LIBS=
SUNDIALS_RPATH=
AS_CASE([$with_sundials],
  [no], [AC_MSG_ERROR([SUNDIALS is required; --without-sundials is not supported])],
  [yes|check|""], [],
  [AS_IF([test -d "$with_sundials"], [],
     [AC_MSG_ERROR([--with-sundials=$with_sundials: no such directory])])
   SUNDIALS_CPPFLAGS="-I$with_sundials/include"
   AS_IF([test -d "$with_sundials/lib64" && test ! -d "$with_sundials/lib"],
     [shellbd_sundials_libdir=$with_sundials/lib64],
     [shellbd_sundials_libdir=$with_sundials/lib])
   SUNDIALS_LDFLAGS="-L$shellbd_sundials_libdir"
   SUNDIALS_RPATH="-R $shellbd_sundials_libdir"])

shellbd_save_CPPFLAGS=$CPPFLAGS
shellbd_save_LDFLAGS=$LDFLAGS
shellbd_save_LIBS=$LIBS
CPPFLAGS="$SUNDIALS_CPPFLAGS $CPPFLAGS"
LDFLAGS="$SUNDIALS_LDFLAGS $LDFLAGS"
LIBS=

# KLU's header: Debian installs it as suitesparse/klu.h, but SUNDIALS'
# sunlinsol_klu.h includes <klu.h>, so the suitesparse directory must be on
# the include path when it exists.
AC_MSG_CHECKING([for the directory of klu.h])
shellbd_klu_dir=
AC_PREPROC_IFELSE([AC_LANG_SOURCE([[#include <klu.h>]])],
  [shellbd_klu_dir="(compiler default)"],
  [for shellbd_d in "$with_sundials/include/suitesparse" \
                    "$prefix/include/suitesparse" \
                    /usr/local/include/suitesparse \
                    /usr/include/suitesparse; do
     AS_IF([test -f "$shellbd_d/klu.h"],
       [shellbd_klu_dir=$shellbd_d
        SUNDIALS_CPPFLAGS="$SUNDIALS_CPPFLAGS -I$shellbd_d"
        CPPFLAGS="-I$shellbd_d $CPPFLAGS"
        break])
   done])
AS_IF([test -z "$shellbd_klu_dir"],
  [AC_MSG_RESULT([not found])
   AC_MSG_ERROR([KLU headers (klu.h) not found: install libsuitesparse-dev (Debian: apt-get install libsuitesparse-dev)])],
  [AC_MSG_RESULT([$shellbd_klu_dir])])
AC_CHECK_HEADERS([klu.h], [],
  [AC_MSG_ERROR([klu.h is not usable: install libsuitesparse-dev])])
AC_DEFINE([SHELLBD_HAVE_KLU], [1], [Define to 1 when SuiteSparse KLU is available.])

_SHELLBD_SUNDIALS_HEADER([sundials/sundials_config.h])
_SHELLBD_SUNDIALS_HEADER([cvode/cvode.h])
_SHELLBD_SUNDIALS_HEADER([kinsol/kinsol.h])
_SHELLBD_SUNDIALS_HEADER([nvector/nvector_serial.h])
_SHELLBD_SUNDIALS_HEADER([sunmatrix/sunmatrix_sparse.h])
_SHELLBD_SUNDIALS_HEADER([sunlinsol/sunlinsol_klu.h])

AC_CACHE_CHECK([the SUNDIALS major version], [shellbd_cv_sundials_major],
  [AC_COMPUTE_INT([shellbd_cv_sundials_major], [SUNDIALS_VERSION_MAJOR],
     [[#include <sundials/sundials_config.h>]],
     [shellbd_cv_sundials_major=unknown])])
AS_IF([test "$shellbd_cv_sundials_major" = unknown],
  [AC_MSG_ERROR([cannot read SUNDIALS_VERSION_MAJOR from sundials/sundials_config.h: install libsundials-dev])])
AS_IF([test "$shellbd_cv_sundials_major" -lt 6],
  [AC_MSG_ERROR([SUNDIALS $shellbd_cv_sundials_major.x is too old: 6.0 or newer is required (Debian: libsundials-dev)])])
AC_DEFINE_UNQUOTED([SHELLBD_SUNDIALS_VERSION_MAJOR], [$shellbd_cv_sundials_major],
  [The major version of the SUNDIALS found by configure.])

# AC_SEARCH_LIBS prepends to LIBS, so the libraries are searched from the
# bottom of the dependency chain up: each ends up after the ones that need it.
# A function already found in an earlier library adds nothing (SUNDIALS 6.x
# bundles N_VNew_Serial and SUNSparseMatrix into libsundials_cvode).
# KLU itself first, for static links (the shared SUNDIALS library needs it).
AC_SEARCH_LIBS([klu_analyze], [klu], [],
  [AC_MSG_ERROR([klu_analyze not found in libklu: install libsuitesparse-dev])])
# SUNDIALS 7.x keeps SUNContext and friends in libsundials_core; 6.x has no
# such library (optional).
AC_SEARCH_LIBS([SUNContext_Create], [sundials_core],
  [AS_CASE([$ac_cv_search_SUNContext_Create],
     [-l*], [AC_DEFINE([SHELLBD_HAVE_SUNDIALS_CORE], [1],
               [Define to 1 when SUNDIALS has libsundials_core (7.x).])])])
_SHELLBD_SUNDIALS_LIB([CVodeCreate], [sundials_cvode])
_SHELLBD_SUNDIALS_LIB([KINCreate], [sundials_kinsol])
_SHELLBD_SUNDIALS_LIB([N_VNew_Serial], [sundials_nvecserial])
_SHELLBD_SUNDIALS_LIB([SUNSparseMatrix], [sundials_sunmatrixsparse])
_SHELLBD_SUNDIALS_LIB([SUNLinSol_KLU], [sundials_sunlinsolklu])
AC_DEFINE([SHELLBD_HAVE_SUNDIALS], [1],
  [Define to 1 when the SUNDIALS libraries (CVODE, KINSOL, KLU) are available.])

SUNDIALS_LIBS=$LIBS
CPPFLAGS=$shellbd_save_CPPFLAGS
LDFLAGS=$shellbd_save_LDFLAGS
LIBS=$shellbd_save_LIBS
AC_SUBST([SUNDIALS_CPPFLAGS])
AC_SUBST([SUNDIALS_LDFLAGS])
AC_SUBST([SUNDIALS_LIBS])
AC_SUBST([SUNDIALS_RPATH])
])
