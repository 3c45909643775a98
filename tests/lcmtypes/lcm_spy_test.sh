#!/usr/bin/env bash
# CTest driver for tools/lcm-spy (as copied to bin/lcm-spy). No display is needed.
#   lcm_spy_test.sh types    LAUNCHER FIXTURE_EXE JAVA CLASSES WORK_DIR
#   lcm_spy_test.sh headless LAUNCHER           (run inside scripts/private-bus; also checks
#                                                 lcm-logplayer-gui beside LAUNCHER)
#   lcm_spy_test.sh errors   LAUNCHER WORK_DIR
set -euo pipefail
# Every type lcmtypes/ defines must reach lcm-spy through the jar.
num_types=$(find "$(dirname "$0")/../../lcmtypes" -name '*.lcm' | wc -l)
mode="$1" launcher="$2"

expect_failure() {  # expect_failure PATTERN COMMAND...: fails with exit 1 and PATTERN on stderr
  local pattern="$1" status=0 output
  shift
  output="$("$@" 2>&1 >/dev/null)" || status=$?
  if [[ $status -ne 1 || "$output" != *"$pattern"* ]]; then
    echo "FAIL: '$*' gave status $status and: $output (wanted 1 and '$pattern')"
    exit 1
  fi
  echo "ok   $pattern"
}

case "$mode" in
  types)
    fixture="$3" java="$4" classes="$5" work="$6"
    rm -rf "$work" && mkdir -p "$work"
    "$fixture" "$work"
    classpath="$("$launcher" --print-classpath)"
    exec "$java" -cp "$classpath:$classes" SpyTypeCheck "$work/manifest.txt"
    ;;
  headless)
    # The real lcm.spy.Spy through the launcher: it scans the classpath, reports the types it found,
    # then fails to open its window. Debian's script dies earlier, on -Xincgc.
    status=0
    output="$(JAVA_TOOL_OPTIONS=-Djava.awt.headless=true \
      "$launcher" --lcm-url='udpm://239.255.76.67:7699?ttl=0' 2>&1)" || status=$?
    echo "$output"
    [[ "$output" == *"Found $num_types LCM types"* ]] || { echo "FAIL: lcm-spy did not find the $num_types types"; exit 1; }
    [[ "$output" == *"HeadlessException"* ]] || { echo "FAIL: lcm-spy did not get to its window"; exit 1; }
    echo "ok   lcm-spy found the $num_types types (status $status from the missing display)"
    player="${launcher%/*}/lcm-logplayer-gui"
    output="$("$player" --help 2>&1)" || true
    [[ "$output" == *"usage: lcm-logplayer-gui"* ]] || { echo "FAIL: $player: $output"; exit 1; }
    echo "ok   lcm-logplayer-gui starts"
    ;;
  errors)
    work="$3"
    rm -rf "$work" && mkdir -p "$work/bin"
    cp "$launcher" "$work/bin/lcm-spy"
    expect_failure "types jar not found" env HBMPC_TYPES_JAR="$work/none.jar" "$launcher"
    expect_failure "types jar hbmpc_msgs.jar not found" env -u HBMPC_TYPES_JAR "$work/bin/lcm-spy"
    touch "$work/types.jar"
    expect_failure "java not found" env PATH="$work/empty" HBMPC_TYPES_JAR="$work/types.jar" \
      /bin/bash "$launcher"
    expect_failure "lcm.jar not found" env HBMPC_LCM_JAR="$work/lcm.jar" \
      HBMPC_TYPES_JAR="$work/types.jar" "$launcher"
    ;;
  *)
    echo "unknown mode $mode" >&2
    exit 2
    ;;
esac
