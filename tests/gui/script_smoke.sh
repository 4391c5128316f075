#!/usr/bin/env bash
# `heft gui --script` end to end under Xvfb: three objects taught, refined and recognised through
# the window unattended; it exits 0 and leaves a screenshot of each main view; a bad script line
# exits 2 and says which.
set -euo pipefail
heft="$1"
with_xvfb="$2"
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
export XDG_CONFIG_HOME="$dir/config"
cat > "$dir/run.script" <<SCRIPT
database $dir/objects.heftdb
snapshots 3
train-arm
teach cube 0
set sim.object=can
set sim.object_index=1
teach can 1
set sim.object=cube
set sim.object_index=2
teach cube 2
refine
expect-recognized cube 2 30
set sim.object=cube
set sim.object_index=0
expect-recognized cube 0 30
recognize on
preview 1
review can 1
view left 2
rgbd-learn 0 tea box
rgbd-scene 3 2
screenshot s
quit
SCRIPT
"$with_xvfb" 1920x1080 "$heft" gui --script "$dir/run.script" --screenshot "$dir/shots"
for view in window stereo 3d review rgbd; do
  test -s "$dir/shots/s-$view.png" || { echo "missing screenshot s-$view.png"; exit 1; }
done
"$heft" db check "$dir/objects.heftdb"
printf 'database %s/objects.heftdb\nfly to the moon\n' "$dir" > "$dir/bad.script"
set +e
out=$("$with_xvfb" 1920x1080 "$heft" gui --script "$dir/bad.script" 2>&1)
rc=$?
set -e
[ "$rc" -eq 2 ] || { echo "bad script exited $rc: $out"; exit 1; }
echo "$out" | grep -q "unknown command 'fly'" || { echo "no message for the bad line: $out"; exit 1; }
echo "gui script smoke: ok"
