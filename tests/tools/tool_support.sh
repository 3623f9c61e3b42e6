# Shared by the tool tests (sourced, not run; CTest runs only test_*.sh): failure counting, a scratch
# folder removed on exit (a test that needs more cleanup sets its own EXIT trap and removes it), and
# the Python the tests use for their fixtures.
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
# Sets $py to Debian's Python 3 (its packages: numpy, scikit-learn), else any python3; without one
# the test is skipped (exit 77).
need_python() {
  py=/usr/bin/python3
  [[ -x $py ]] || py=$(command -v python3) || { echo "SKIP: python3 is not installed"; exit 77; }
}
