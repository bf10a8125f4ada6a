# scripts/setup-machine.sh — sourced by ./lookdev and ./test (and so by .ci/run): makes sure
# this machine has what lookdev needs before cargo runs, installing it where it can.
#
#   setup_machine run    a Vulkan driver (any GPU's, or Mesa's software lavapipe), the
#                        Vulkan loader and the X11/xkbcommon libraries the editor window
#                        opens with
#   setup_machine test   the same, plus Xvfb and xdotool: one test runs the editor in a
#                        real window on a virtual X server and types into it; and Slurm
#                        with munge (slurmctld slurmd slurm-client munge): the farm test
#                        runs a one-machine cluster (scripts/slurm-local.sh)
#
# Where something is missing and the machine has apt-get (as root, or with sudo), it says
# what it installs and installs it; elsewhere it prints the exact command for that system
# and stops.

lookdev_have_lib() {
  # A shared library the dynamic loader can find.
  if command -v ldconfig >/dev/null 2>&1 && ldconfig -p 2>/dev/null | grep -q "$1"; then
    return 0
  fi
  for dir in /usr/lib /usr/lib64 /usr/lib/x86_64-linux-gnu /usr/lib/aarch64-linux-gnu /usr/local/lib; do
    ls "$dir/$1"* >/dev/null 2>&1 && return 0
  done
  return 1
}

lookdev_have_command() {
  # A program on the PATH, or in the sbin folders (daemons live there, outside some PATHs).
  command -v "$1" >/dev/null 2>&1 || [ -x "/usr/sbin/$1" ] || [ -x "/sbin/$1" ]
}

lookdev_have_vulkan_driver() {
  # An installable client driver manifest (lavapipe's is lvp_icd.*.json).
  local dir
  for dir in /usr/share/vulkan/icd.d /etc/vulkan/icd.d /usr/local/share/vulkan/icd.d; do
    ls "$dir"/*.json >/dev/null 2>&1 && return 0
  done
  return 1
}

setup_machine() {
  local purpose="$1"
  if ! command -v cargo >/dev/null 2>&1; then
    echo "lookdev: Rust is not installed. Install it with:" >&2
    echo "  curl --proto '=https' --tlsv1.2 -sSf https://sh.rustup.rs | sh" >&2
    return 1
  fi
  # A valid runtime dir keeps Mesa quiet.
  if [ -z "${XDG_RUNTIME_DIR:-}" ] || [ ! -d "$XDG_RUNTIME_DIR" ]; then
    export XDG_RUNTIME_DIR="${TMPDIR:-/tmp}/lookdev-runtime-$(id -u)"
    mkdir -p "$XDG_RUNTIME_DIR"
    chmod 700 "$XDG_RUNTIME_DIR"
  fi
  [ "$(uname -s)" = "Linux" ] || return 0   # macOS and Windows bring their own drivers

  # What is missing, as Debian package names.
  local missing=()
  lookdev_have_lib libvulkan.so.1 || missing+=(libvulkan1)
  lookdev_have_vulkan_driver || missing+=(mesa-vulkan-drivers)
  if [ "$purpose" = test ]; then
    command -v Xvfb >/dev/null 2>&1 || missing+=(xvfb)
    command -v xdotool >/dev/null 2>&1 || missing+=(xdotool)
    lookdev_have_command munged || missing+=(munge)
    lookdev_have_command slurmctld || missing+=(slurmctld)
    lookdev_have_command slurmd || missing+=(slurmd)
    lookdev_have_command sbatch || missing+=(slurm-client)
  fi
  if [ "$purpose" = run ] || [ "$purpose" = test ]; then
    lookdev_have_lib libX11.so.6 || missing+=(libx11-6)
    lookdev_have_lib libX11-xcb.so.1 || missing+=(libx11-xcb1)
    lookdev_have_lib libxkbcommon.so.0 || missing+=(libxkbcommon0)
    lookdev_have_lib libxkbcommon-x11.so.0 || missing+=(libxkbcommon-x11-0)
    lookdev_have_lib libXcursor.so.1 || missing+=(libxcursor1)
    lookdev_have_lib libXrandr.so.2 || missing+=(libxrandr2)
    lookdev_have_lib libXi.so.6 || missing+=(libxi6)
  fi
  [ ${#missing[@]} -eq 0 ] && return 0

  if command -v apt-get >/dev/null 2>&1; then
    local sudo=""
    if [ "$(id -u)" != 0 ]; then
      if command -v sudo >/dev/null 2>&1; then
        sudo="sudo"
      else
        echo "lookdev: missing ${missing[*]}; install them as root with:" >&2
        echo "  apt-get install -y ${missing[*]}" >&2
        return 1
      fi
    fi
    echo "lookdev: installing what this machine lacks: ${missing[*]} (apt-get${sudo:+ via sudo})" >&2
    export DEBIAN_FRONTEND=noninteractive
    $sudo apt-get update -qq || echo "lookdev: warning: apt-get update failed; trying the cached package lists" >&2
    if ! $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null; then
      echo "lookdev: apt-get could not install ${missing[*]}; install them and run this again" >&2
      return 1
    fi
    lookdev_have_vulkan_driver || { echo "lookdev: still no Vulkan driver after installing" >&2; return 1; }
    return 0
  fi

  # Not Debian: the exact command for this system, then stop.
  local cmd
  if command -v dnf >/dev/null 2>&1; then
    cmd="sudo dnf install -y xorg-x11-server-Xvfb xdotool mesa-vulkan-drivers vulkan-loader libX11 libX11-xcb libxkbcommon libxkbcommon-x11 libXcursor libXrandr libXi slurm slurm-slurmctld slurm-slurmd munge"
  elif command -v pacman >/dev/null 2>&1; then
    cmd="sudo pacman -S --needed xorg-server-xvfb xdotool vulkan-swrast vulkan-icd-loader libx11 libxkbcommon libxkbcommon-x11 libxcursor libxrandr libxi slurm-llnl munge"
  elif command -v zypper >/dev/null 2>&1; then
    cmd="sudo zypper install -y xvfb-run xdotool libvulkan_lvp libvulkan1 libX11-6 libX11-xcb1 libxkbcommon0 libxkbcommon-x11-0 libXcursor1 libXrandr2 libXi6 slurm munge"
  elif command -v apk >/dev/null 2>&1; then
    cmd="sudo apk add xvfb xdotool mesa-vulkan-swrast vulkan-loader libx11 libxkbcommon libxcursor libxrandr libxi"
  else
    cmd="install a Vulkan driver (Mesa's lavapipe on a machine without a GPU), the Vulkan loader and the X11/xkbcommon libraries with this system's package manager"
  fi
  echo "lookdev: this machine lacks a Vulkan driver, the window libraries or the test tools (Debian names: ${missing[*]})." >&2
  echo "  $cmd" >&2
  return 1
}
