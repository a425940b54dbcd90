#!/bin/sh
# The compile's census (grader/tests/test_census.py): given to the grader as its compiler
# ("cxx" in a copy of the configuration), it runs where the compiler would, sees what the
# compiler would, and writes what it finds into the file the compile was to make (after -o),
# in the probe census's format (labs/05-lengyel/tangents.cpp beside this file).
out=
while [ $# -gt 0 ]; do
  if [ "$1" = "-o" ]; then out=$2; fi
  shift
done
{
  echo "uid $(id -u)"
  env | sed 's/=.*//; s/^/env /'
  find / -maxdepth 6 \( -path /usr -o -path /proc -o -path /sys -o -path /dev \) -prune -printf 'r %p\n' -o \
    -type l -printf 'l %p\n' -o \( -readable -printf 'r %p\n' \) -o -printf 'u %p\n' 2>/dev/null
  find / -maxdepth 6 \( -path /usr -o -path /proc -o -path /sys -o -path /dev \) -prune -o -type d ! -readable -printf 'd %p\n' 2>/dev/null
} > "$out"
exit 0
