#!/usr/bin/env bash
# with_xvfb.sh WxH COMMAND...: runs COMMAND on a private Xvfb and returns COMMAND's exit status.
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
DISPLAY=":$display" "$@"
rc=$?
kill "$xvfb_pid" 2>/dev/null
wait "$xvfb_pid" 2>/dev/null
rm -rf "$fifo_dir"
exit $rc
