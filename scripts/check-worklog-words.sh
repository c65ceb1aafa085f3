#!/usr/bin/env bash
# Keeps words about how the work was organised out of the repository.
#
# Usage: scripts/check-worklog-words.sh [--help]
#
# Greps every file git tracks (code, tests, config, docs, scripts, ros, viewer, tools, bench;
# binary files are skipped) for:
#   - numbered work periods and the word for a sitting of work;
#   - references to tracker numbers (the word for a tracker item followed by a number, or "#N");
#   - the roles of the people who did the work;
#   - dated diary headings: a Markdown heading that starts with a date (YYYY-MM...);
#   - paths of one particular machine: under /work, /home/NAME, /root, /tmp/NAME (a mktemp
#     template /tmp/NAME_XXXXXX is not one).
# Prints file:line:text for each hit and exits 1 if there is any, 0 when the tree is clean.
# The script itself holds the patterns and is not scanned. Run it from anywhere in the work tree.
set -euo pipefail

if [[ "${1:-}" == --help || "${1:-}" == -h ]]; then
  sed -n '2,15p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi
if [[ $# -gt 0 ]]; then
  echo "error: unknown argument '$1' (see --help)" >&2
  exit 2
fi

root=$(git -C "$(dirname "$0")" rev-parse --show-toplevel)
cd "$root"
self="scripts/$(basename "$0")"

# One Perl-compatible regex per kind; (?i) makes a part case-insensitive.
patterns=(
  # numbered work periods (singular or plural, with a space, "_" or "-" before the number)
  '(?i)\bsessions?[ _-]?[0-9]+'
  '(?i)\bsittings?\b'
  # tracker references, also as "#N" (not a CSS colour, an HTML entity, a URL fragment or a
  # shell "$#")
  '(?i)\bissues?[ _-]?#?[0-9]+'
  '(?<![\w&#/$"'"'"'=:.-])#[0-9]{1,5}\b(?![0-9a-fA-F])'
  # roles
  '(?i)\b(the|our|a|by the|with the)\s+lead\b(?!\s+(to|into|through|from|in|on|at)\b)'
  '(?i)\blead(\x27s|,\s+after|\))'
  '(?i)\breviewers?\b'
  '(?i)\bfounding\s+engineers?\b'
  '\bCEOs?\b'
  # dated diary headings
  '^\s*#{1,6}\s+\(?[12][0-9]{3}-[01][0-9]'
  # paths of a particular machine
  '(?<![\w.~-])/(work|root)/'
  '(?<![\w.~-])/home/[A-Za-z0-9_.-]+'
  # (a mkdtemp/mktemp template such as "/tmp/NAME_XXXXXX" names no particular machine's file)
  '(?<![\w.~-])/tmp/(?![A-Za-z0-9_.-]*XXXXXX)[A-Za-z0-9_.$-]'
)
join() { local out="" p; for p in "$@"; do out+="${out:+|}(?:$p)"; done; printf '%s' "$out"; }
regex=$(join "${patterns[@]}")

# CSS files hold colours such as "#333": the "#N" pattern does not apply to them.
mapfile -d '' files < <(git ls-files -z | grep -zv -x -F "$self")
css=() other=()
for f in "${files[@]}"; do
  [[ -f "$f" ]] || continue
  if [[ "$f" == *.css ]]; then css+=("$f"); else other+=("$f"); fi
done
no_hash=("${patterns[@]}"); unset 'no_hash[3]'
regex_css=$(join "${no_hash[@]}")

status=0
hits=$(
  { [[ ${#other[@]} -gt 0 ]] && printf '%s\0' "${other[@]}" | xargs -0 grep -nIHP -- "$regex" || true
    [[ ${#css[@]} -gt 0 ]] && printf '%s\0' "${css[@]}" | xargs -0 grep -nIHP -- "$regex_css" || true
  } )
if [[ -n "$hits" ]]; then
  printf '%s\n' "$hits"
  n=$(printf '%s\n' "$hits" | wc -l)
  echo "check-worklog-words: $n line(s) with work-log words (see --help)" >&2
  status=1
fi
exit $status
