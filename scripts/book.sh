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
#   - any external URL that a built page would load: a script, stylesheet, font, image or
#     frame on another host, a url() or @import in the book's CSS, a request in its
#     JavaScript, or a code block that would ask the Rust playground (play.rust-lang.org)
#     for its crate list (book.js does, on every page with a `.playground` block);
#   - a link between pages to a page or an anchor that does not exist;
#   - a sidebar entry whose text is not its page's title (mdBook's automatic labels are
#     off, book.toml: the titles carry the numbers, 1.4 and 1.4.1, and must agree);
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
# and the book builds in seconds either way. On two cores: 253 s to install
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

# Nothing a page loads comes from another host, links between pages land, and the
# sidebar says what each page's title says.
python3 - docs/book <<'PY' || complain "the built book loads from the network, links nowhere, or has a sidebar entry that is not its page's title (above)"
import html, pathlib, re, sys

book = pathlib.Path(sys.argv[1])
bad = []
external = re.compile(r"^\s*(https?:)?//", re.I)
pages = sorted(book.glob("*.html"))
ids = {p.name: set(re.findall(r'\bid="([^"]+)"', p.read_text())) for p in pages}

def text(fragment):
    return " ".join(html.unescape(re.sub(r"<[^>]+>", "", fragment)).split())

for page in pages:
    src = page.read_text()
    # What a page loads: scripts, stylesheets, fonts (preloads), images, frames, media.
    for tag, attrs in re.findall(
            r"<(script|link|img|iframe|source|video|audio|embed|object|track|input)\b([^>]*)>", src, re.I):
        if tag.lower() == "link" and re.search(r"\brel\s*=\s*[\"']?(canonical|alternate|author|license)\b", attrs, re.I):
            continue  # names a page, loads nothing
        for attr, url in re.findall(r"\b(src|href|data|srcset|poster)\s*=\s*[\"']([^\"']*)[\"']", attrs, re.I):
            if any(external.match(u) for u in url.split(",")):
                bad.append(f"{page.name}: <{tag} {attr}={url}> loads from another host")
    for url in re.findall(r"url\(\s*[\"']?([^\"')]+)", src):
        if external.match(url):
            bad.append(f"{page.name}: url({url}) in a style loads from another host")
    if re.search(r'class="[^"]*\bplayground\b', src):
        bad.append(f"{page.name}: a .playground code block (book.js would ask play.rust-lang.org for its crates)")
    if "play.rust-lang.org" in src:
        bad.append(f"{page.name}: names the Rust playground's host")
    # Links between pages: the page exists, and so does the anchor.
    for target in re.findall(r'<a\b[^>]*\bhref="([^"]+)"', src):
        if re.match(r"^[a-z]+:|^//|^#$", target, re.I):
            continue
        name, _, anchor = target.partition("#")
        name = name or page.name
        if not name.endswith(".html"):
            continue  # a figure or another file: the figures check covers pictures
        if name not in ids:
            bad.append(f"{page.name}: link to {target}: no page {name}")
        elif anchor and html.unescape(anchor) not in ids[name]:
            bad.append(f"{page.name}: link to {target}: {name} has no anchor #{anchor}")

for css in book.rglob("*.css"):
    for url in re.findall(r"(?:url\(\s*[\"']?|@import\s+[\"'])([^\"')]+)", css.read_text()):
        if external.match(url):
            bad.append(f"{css.relative_to(book)}: {url} loads from another host")
# JavaScript: a string that is an external URL is a request waiting to happen. book.js
# holds the playground's two, which it uses only on a page with a .playground block
# (checked above).
playground = {"https://play.rust-lang.org/meta/crates", "https://play.rust-lang.org/evaluate.json"}
for js in book.rglob("*.js"):
    for url in re.findall(r"[\"'`]((?:https?:)?//[A-Za-z0-9][^\"'`\s]*)[\"'`]", js.read_text()):
        if url not in playground and not url.startswith("http://www.w3.org/"):
            bad.append(f"{js.relative_to(book)}: the script holds the URL {url}")

# The sidebar (mdBook writes it into toc-*.js): every entry's text, with its label if
# it has one, is the title of the page it links to.
toc = next(book.glob("toc-*.js"), None) or book / "toc.js"
entries = re.findall(r'<a href="([^"#]+\.html)"[^>]*>(.*?)</a>', toc.read_text())
if not entries:
    bad.append(f"{toc.name}: no sidebar entries found")
for href, label in entries:
    page = book / href
    main = page.read_text().partition("<main")[2] if page.exists() else ""
    h1 = re.search(r"<h1\b[^>]*>(.*?)</h1>", main, re.S)
    title = text(h1.group(1)) if h1 else "(no title)"
    if text(label) != title:
        bad.append(f"sidebar: '{text(label)}' links to {href}, whose title is '{title}'")

for b in bad:
    print("book:", b)
sys.exit(1 if bad else 0)
PY

# Each chapter's main line (before its "Going deeper") within what a learner reads in a
# sitting: ~8 screens of 1000 px at 1200 px wide (refused past 9, so that a font's
# rendering on another machine cannot fail a chapter at 8.6), measured in headless
# Chromium when it is installed, else estimated from the word count.
python3 scripts/book_screens.py 9.0 || complain "a chapter's main line is over its screen budget (above)"

[ "$fail" = 0 ] || exit 1
echo "book: built docs/book/ ($(ls docs/book/*.html | wc -l) pages), math rendered, nothing loaded from another host, links and sidebar checked"
