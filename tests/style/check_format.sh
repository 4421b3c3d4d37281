#!/usr/bin/env bash
# Fails when a C++ source differs from what clang-format (the committed .clang-format) makes of it.
# usage: check_format.sh CLANG_FORMAT SOURCE_DIR
set -euo pipefail
clang_format=$1
cd "$2"
mapfile -t files < <(find engine decomposition io app tests bench -name '*.cpp' -o -name '*.hpp' | sort)
"$clang_format" --dry-run --Werror "${files[@]}"
echo "clang-format: ${#files[@]} files formatted"
