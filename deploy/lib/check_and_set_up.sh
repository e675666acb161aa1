# Sourced by the deploy/*.sh wrappers of a Python entry point.
# check_and_set_up SCRIPT ARGS...: unless ARGS ask for --help, checks ARGS with SCRIPT --check-only
# (a typo must not wait for the set-up, on a fresh machine a whole build), then sets up.
check_and_set_up() {
  local script="$1"
  shift
  case " $* " in
    *" -h "* | *" --help "*) return 0 ;;
  esac
  # A fresh Debian may have no python3 yet: the set-up installs it, and the entry point checks after.
  [ ! -x /usr/bin/python3 ] || /usr/bin/python3 "${script}" --check-only "$@"
  "$(dirname "${BASH_SOURCE[0]}")/../setup.sh"
}
