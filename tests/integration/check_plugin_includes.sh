#!/usr/bin/env bash
# Plugins include only what an out-of-tree plugin could include too: headers
# of their own folder, installed headers (the SDK and the support libraries of
# sdk/support/), and system or third-party headers. A quoted include or an
# <aom/...> include that resolves to none of those (a framework header, a
# header of another plugin's folder) is named with its file and line.
#
# Usage: check_plugin_includes.sh SOURCE_DIR
set -euo pipefail
source_dir=$(realpath "$1")
installed_roots=("$source_dir/sdk/include")
for support_include in "$source_dir"/sdk/support/*/include; do
  [[ -d "$support_include" ]] && installed_roots+=("$support_include")
done

include_pattern='^[[:space:]]*#[[:space:]]*include[[:space:]]*([<"])([^>"]+)[>"]'
status=0
while IFS= read -r file; do
  folder=$(dirname "$file")
  relative="${file#"$source_dir"/plugins/}"
  plugin_root="$source_dir/plugins/${relative%%/*}"
  line_number=0
  while IFS= read -r line; do
    line_number=$((line_number + 1))
    [[ "$line" =~ $include_pattern ]] || continue
    delimiter="${BASH_REMATCH[1]}" header="${BASH_REMATCH[2]}"
    # <...> outside aom/ is a system or third-party header.
    [[ "$delimiter" == "<" && "$header" != aom/* ]] && continue
    # Quoted and found next to the file, without leaving the plugin's folder ("../other/x.hpp").
    if [[ "$delimiter" == '"' && -f "$folder/$header" ]]; then
      resolved=$(realpath "$folder/$header")
      [[ "$resolved" == "$plugin_root"/* ]] && continue
    fi
    found=0
    for root in "${installed_roots[@]}"; do
      [[ -f "$root/$header" ]] && found=1 && break
    done
    ((found)) && continue
    closing='"'
    [[ "$delimiter" == "<" ]] && closing='>'
    echo "${file#"$source_dir"/}:$line_number: includes $delimiter$header$closing:" \
         "neither in the plugin's folder nor an installed header (sdk/include, support/*/include);" \
         "move what plugins share into the SDK or a support library" >&2
    status=1
  done < "$file"
done < <(find "$source_dir/plugins" \( -name '*.cpp' -o -name '*.hpp' \) | sort)

if ((status == 0)); then echo "every include under plugins/ is the plugin's own, installed, or a system header"; fi
exit $status
