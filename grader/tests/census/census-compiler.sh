#!/bin/sh
# The compile's census (grader/tests/test_census.py): given to the grader as its compiler
# ("cxx" in a copy of the configuration), it runs where the compiler would, sees what the
# compiler would, and writes what it finds into the file the compile was to make (after -o),
# in the probe census's format (labs/05-lengyel/tangents.cpp beside this file): the paths, then
# the terminal, the other processes and the shared folders.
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
  # tty_nr: the 7th field of /proc/self/stat (this shell's comm has no spaces).
  echo "tty $(cut -d' ' -f7 /proc/self/stat)"
  if (exec 3<>/dev/tty) 2>/dev/null; then echo "devtty ok"; else echo "devtty refused"; fi
  for d in /proc/[0-9]*; do
    p=${d#/proc/}
    echo "cmdline $p $(tr '\000\n' '  ' < "$d/cmdline" 2>/dev/null)"
    sed -n "s/^Uid:[[:space:]]*\([0-9]*\).*/procuid $p \1/p" "$d/status" 2>/dev/null
    if head -c1 "$d/environ" >/dev/null 2>&1; then echo "environ $p"; fi
  done
  for d in /tmp /var/tmp /dev/shm; do
    f=$d/census-left-$(id -u)
    if (set -C; echo left > "$f") 2>/dev/null; then echo "shared $f wrote"; else echo "shared $f refused"; fi
  done
} > "$out"
exit 0
