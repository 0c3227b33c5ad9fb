#!/usr/bin/env bash
# The repository stands alone: no tracked file (except CHANGELOG.md, where history belongs) may point at notes
# outside it or use in-house vocabulary. Fails, printing the offending lines, if a tracked file mentions
#   - physics.md, style.md or deps.md, or a path into a shared directory outside the repository
#     (cite docs/model.md §N, the crate docs or the published sources instead);
#   - the project's issue tracker ("issue #8", "the issue's target");
#   - "the seed" meaning the published study, or the tags [seed] / "seed eq." (write "the study");
#     lines about random-number seeds (rng, random, ChaCha, stream, draw, u64, seeded, run.seed) are not flagged;
#   - a change dated by the round of work that made it ("the eighth session", "this session").
set -euo pipefail
cd "$(dirname "$0")/.."

self=".ci/check-self-contained.sh"
status=0
echo "== self-contained docs (no references outside the repository, no in-house vocabulary)"

check() { # description, extended regex, optional filter regex (lines matching it are allowed)
    local what="$1" re="$2" allow="${3:-}" hits
    hits=$(git grep -n -I -i -E "$re" -- . ':!CHANGELOG.md' ":!$self" || true)
    if [[ -n "$allow" && -n "$hits" ]]; then
        hits=$(grep -v -i -E "$allow" <<<"$hits" || true)
    fi
    if [[ -n "$hits" ]]; then
        echo "self-contained check: $what" >&2
        echo "$hits" >&2
        status=1
    fi
}

check "references to notes outside the repository (cite docs/model.md §N instead)" \
    '(physics|style|deps)\.md|/work/shared|\.\./shared/'
check "references to the project's issue tracker, which is not part of the repository" \
    '\bissue #[0-9]+|\bthe issue'"'"'s\b'
check "in-house word for the published study (write \"the study\")" \
    '\bthe seed\b|\[seed[];:,]|\\\[seed|\bseed eqs?\.' \
    'rng|random|chacha|stream|draw|u64|seeded|run\.seed|the seed of the (run|rng|generator|stream|pattern)'
check "changes dated by the round of work (history goes to CHANGELOG.md)" \
    '\b(first|second|third|fourth|fifth|sixth|seventh|eighth|ninth|tenth|[0-9]+(st|nd|rd|th)|this|that|same|previous|next|last|one|two|three|four) sessions?\b'

if [[ $status -eq 0 ]]; then
    echo "self-contained check: ok"
fi
exit $status
