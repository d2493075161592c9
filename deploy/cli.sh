# The command-line conventions of the project's shell scripts, sourced by each of them:
#   source "$root/deploy/cli.sh"
#   cli_standard "deploy/launch.sh CASE.textproto [options]" "$@"
# --help or -h anywhere prints "Usage: ..." and the script's header comment, exit 0; --version
# prints "NAME thinfsi X.Y.Z" (project(VERSION) of CMakeLists.txt), exit 0. cli_unknown NAME ARG
# refuses an argument: one line naming it, exit 2 (bad input, as for the executables).

cli_version() {  # the project's version, from the top CMakeLists.txt
  sed -n 's/^project(thinfsi VERSION \([0-9.]*\).*/\1/p' "$(dirname "${BASH_SOURCE[0]}")/../CMakeLists.txt"
}

cli_standard() {  # cli_standard USAGE "$@"
  local usage=$1 arg script=${BASH_SOURCE[1]}
  shift
  for arg in "$@"; do
    case $arg in
      -h|--help)
        echo "Usage: $usage"
        # The header comment: every line after the first up to the first that is not a comment.
        sed -n '2,${/^#/!q;s/^# \{0,1\}//;p}' "$script"
        exit 0 ;;
      --version) echo "$(basename "$script") thinfsi $(cli_version)"; exit 0 ;;
    esac
  done
}

cli_unknown() {  # cli_unknown NAME ARG: exits 2
  echo "$1: unknown option '$2'; run with --help for the options" >&2
  exit 2
}
