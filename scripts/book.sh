#!/usr/bin/env bash
# Builds the book (docs/ → docs/book/) with its math rendered at build time, and fails on
# anything that would show a reader raw TeX or need the network:
#   - a warning or error from mdbook or mdbook-katex (mdbook-katex only warns on a TeX
#     parse error and still exits 0, so its stderr is what tells);
#   - control characters in docs/src (a "\a" or "\f" that an editor or a script turned
#     into BEL or form feed);
#   - MathJax-style delimiters \( \) \[ \] in the chapters' prose (the book's delimiters
#     are $ and $$, which mdbook-katex reads before Markdown can eat a backslash);
#   - a KaTeX error or a stray $ in the built pages (math that did not render);
#   - any link to a CDN or to MathJax in the built HTML (the book must read offline);
#   - a picture that a chapter shows and docs/src/figures does not have.
#
# The tools are installed once, at pinned versions, into $BOOK_TOOLS (default
# target/book-tools): mdbook 0.5.3 (the version mdbook-katex 0.10.0 is built against;
# with 0.5.4 it warns on every build) and mdbook-katex 0.10.0, which bundles KaTeX
# 0.16.4 — the version of the stylesheet and fonts in docs/src/katex/.
set -euo pipefail
cd "$(dirname "$0")/.."

tools=${BOOK_TOOLS:-$PWD/target/book-tools}
# Unoptimised builds (`--debug`, without debug info): CI installs the tools on every run,
# and the book builds in seconds either way. On a 2-core 2.0 GHz Xeon: 253 s to install
# them and 5.8 s to build the book, against 353 s for this whole script with optimised
# builds (mdbook-katex's release profile asks for LTO) and 1.7 s for the book.
install() { # name version [cargo install options]
    if ! "$tools/bin/$1" --version 2>/dev/null | grep -q "$2"; then
        CARGO_PROFILE_DEV_DEBUG=0 cargo install --debug --locked --quiet --version "$2" --root "$tools" "${@:3}" "$1"
    fi
}
# mdbook without `serve` and `watch` (a web server and a file watcher) builds in half
# the time; `mdbook build` is all this script needs.
install mdbook 0.5.3 --no-default-features --features search
install mdbook-katex 0.10.0
export PATH="$tools/bin:$PATH"

fail=0
complain() { echo "book: $*" >&2; fail=1; }

# Control characters (everything below 0x20 but tab and newline) in the sources.
if grep -nP '[\x00-\x08\x0b-\x1f]' docs/src/*.md; then
    complain "control characters in docs/src (above)"
fi

# MathJax delimiters in prose: outside fenced code blocks and inline code.
for f in docs/src/*.md; do
    awk -v f="$f" '
        /^[[:space:]]*```/ { fence = !fence; next }
        fence { next }
        { line = $0; gsub(/`[^`]*`/, "", line)
          if (line ~ /\\[][()]/) { print f ":" NR ": " $0; bad = 1 } }
        END { exit bad }' "$f" || complain "MathJax-style delimiters in $f (above); use \$…\$ and \$\$…\$\$"
done

# Every picture a chapter shows must exist (mdbook does not check).
for img in $(grep -oh '](figures/[^)]*)' docs/src/*.md | sed 's/^](//; s/)$//' | sort -u); do
    [ -f "docs/src/$img" ] || complain "docs/src/$img is shown by a chapter but does not exist"
done

rm -rf docs/book
log=$(mktemp)
mdbook build docs 2>"$log" || { cat "$log" >&2; complain "mdbook build failed"; }
if grep -E 'WARN|ERROR' "$log"; then
    complain "warnings from the build (above)"
fi
rm -f "$log"

pages=(docs/book/introduction.html docs/book/ch1-*.html docs/book/appendix-*.html)
if grep -l 'katex-error' "${pages[@]}"; then
    complain "KaTeX could not parse some math in the pages above"
fi
# A $ left in the text of a page (outside code) is a delimiter that did not pair up.
for p in "${pages[@]}"; do
    stray=$(sed -e 's/<code[^>]*>[^<]*<\/code>//g' "$p" | sed -e '/<pre/,/<\/pre>/d' | grep -n '\$' || true)
    [ -z "$stray" ] || { echo "$p: $stray"; complain "unrendered \$ in $p"; }
done
if grep -rliE 'mathjax|cdn\.|jsdelivr|unpkg|cdnjs|googleapis' docs/book --include='*.html' --include='*.css' --include='*.js'; then
    complain "the built book links to a CDN or MathJax (files above)"
fi
for p in "${pages[@]}"; do
    grep -q 'class="katex"' "$p" || complain "no rendered math in $p"
done

# Each chapter's main line (before its "Going deeper") within what a learner reads in a
# sitting: ~8 screens of 1000 px at 1200 px wide (refused past 9, so that a font's
# rendering on another machine cannot fail a chapter at 8.6), measured in headless
# Chromium when it is installed, else estimated from the word count.
python3 scripts/book_screens.py 9.0 || complain "a chapter's main line is over its screen budget (above)"

[ "$fail" = 0 ] || exit 1
echo "book: built docs/book/ ($(ls docs/book/*.html | wc -l) pages), math rendered, no CDN"
