#!/usr/bin/env bash
# CTest driver: C++ writes the known messages, the Java check decodes and compares them.
#   java_decode_test.sh FIXTURE_EXE JAVA CLASSPATH WORK_DIR
set -euo pipefail
fixture="$1" java="$2" classpath="$3" work="$4"
rm -rf "$work"
mkdir -p "$work"
"$fixture" "$work"
exec "$java" -cp "$classpath" JavaDecodeCheck "$work"
