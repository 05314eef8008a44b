#!/bin/sh
# header_test.sh: compiles the public header alone, strictly.
#
#   header_test.sh c   COMPILER INCLUDE_DIR SOURCE OUT_DIR
#   header_test.sh cxx COMPILER INCLUDE_DIR SOURCE OUT_DIR [LIBRARY]
#
# c:   SOURCE as C99 with -std=c99 -pedantic -Werror -Wall -Wextra.
# cxx: SOURCE as C++11 with -std=c++11 -pedantic -Werror -Wall -Wextra; with
#      LIBRARY (the shared library) also links the program and runs it.
# Exits 77 (skipped) when COMPILER is empty or not found.
set -u
mode=$1 compiler=$2 include=$3 source=$4 outdir=$5
library=${6:-}

case $compiler in
"" | *-NOTFOUND)
    echo "header test ($mode): no compiler found: skipped"
    exit 77 ;;
esac
if ! command -v "$compiler" >/dev/null 2>&1; then
    echo "header test ($mode): compiler $compiler not found: skipped"
    exit 77
fi

case $mode in
c) flags="-std=c99 -pedantic -Werror -Wall -Wextra" ;;
cxx) flags="-std=c++11 -pedantic -Werror -Wall -Wextra" ;;
*) echo "header_test.sh: unknown mode $mode" >&2; exit 2 ;;
esac

mkdir -p "$outdir" || exit 1
name=$(basename "$source")
obj="$outdir/${name%.*}.o"

run() {
    echo "+ $*"
    "$@"
}

# shellcheck disable=SC2086 # flags is a word list on purpose
run "$compiler" $flags -I "$include" -c "$source" -o "$obj" || {
    echo "FAILED: include/emolip.h does not compile alone ($mode, $compiler)"
    exit 1
}
if [ -n "$library" ]; then
    exe="$outdir/${name%.*}"
    libdir=$(dirname "$library")
    run "$compiler" "$obj" -o "$exe" "$library" "-Wl,-rpath,$libdir" || {
        echo "FAILED: cannot link a C++ program against $library"
        echo "(undefined emolip_* symbols: the header lacks C linkage or the"
        echo " library does not export them; other undefined symbols: the"
        echo " library itself does not link completely)"
        exit 1
    }
    run "$exe"
    rc=$?
    if [ "$rc" -ne 0 ]; then
        echo "FAILED: $exe exited with status $rc"
        exit 1
    fi
fi
echo "header test ($mode, $compiler): ok"
