#!/usr/bin/env bash
# with_xvfb.sh WxH COMMAND...: runs COMMAND on a private Xvfb, managed by openbox, and returns
# COMMAND's exit status. The window manager makes focus and frames real: a window's title bar and
# borders must fit the screen too, and a dialog takes focus the way it does on a desktop.
# Why not xvfb-run: under parallel ctest its display-number guess races, and its clean-up exits 5
# (hiding the command's own status) when its temporary folder cannot be removed. Xvfb -displayfd
# picks a free display itself, and no auth file is needed for a server that listens on no TCP port.
set -u
screen="$1"; shift
fifo_dir=$(mktemp -d)
mkfifo "$fifo_dir/display"
Xvfb -displayfd 3 -screen 0 "${screen}x24" -nolisten tcp 3>"$fifo_dir/display" 2>"$fifo_dir/log" &
xvfb_pid=$!
display=""
read -r -t 30 display <"$fifo_dir/display" || true
if [ -z "$display" ]; then
  echo "with_xvfb.sh: Xvfb did not start:" >&2
  cat "$fifo_dir/log" >&2
  kill "$xvfb_pid" 2>/dev/null
  rm -rf "$fifo_dir"
  exit 1
fi
wm_pid=""
if command -v openbox >/dev/null; then
  # A private configuration home: no user's openbox settings, and a clean session every run.
  mkdir -p "$fifo_dir/config"
  XDG_CONFIG_HOME="$fifo_dir/config" DISPLAY=":$display" \
    openbox --sm-disable --startup "touch $fifo_dir/wm-ready" >"$fifo_dir/wm.log" 2>&1 &
  wm_pid=$!
  # openbox runs its --startup command once it manages the screen: wait for that (up to 10 s).
  for _ in $(seq 100); do
    [ -e "$fifo_dir/wm-ready" ] && break
    sleep 0.1
  done
  if [ ! -e "$fifo_dir/wm-ready" ]; then
    echo "with_xvfb.sh: openbox did not start:" >&2
    cat "$fifo_dir/wm.log" >&2
  fi
else
  echo "with_xvfb.sh: openbox is not installed: running without a window manager" >&2
fi
export HEFT_TEST_WM="${wm_pid:+openbox}"
DISPLAY=":$display" "$@"
rc=$?
[ -n "$wm_pid" ] && kill "$wm_pid" 2>/dev/null
kill "$xvfb_pid" 2>/dev/null
wait "$xvfb_pid" 2>/dev/null
rm -rf "$fifo_dir"
exit $rc
