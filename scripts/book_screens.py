"""The length of each chapter's main line (everything before "## Going deeper"), in
screens of 1000 px at a 1200 px wide window: what a learner reads before the chapter's
optional part. `python3 scripts/book_screens.py BUDGET` prints one line per chapter and
exits 1 if one is over BUDGET screens.

With Chromium (`chromium-headless-shell`, or `chromium` run headless) and Pillow
installed it builds a copy of the book whose
chapters stop at their "Going deeper", screenshots each page in a 30 000 px tall window
and takes the last row of the content column that is not background. Without them it
counts words instead, at 400 words per screen (the rendered pages of this book run
340–420 words per screen, fewer where a chapter has figures), leaving out the answers
folded under `<details>`, which the page shows as one line, and says so.
"""
import pathlib
import re
import shutil
import subprocess
import sys
import tempfile

WORDS_PER_SCREEN = 400
budget = float(sys.argv[1])
src = pathlib.Path("docs/src")


def main_line(text):
    i = text.find("\n## Going deeper")
    return text if i < 0 else text[:i] + "\n"


chapters = sorted(src.glob("ch1-*.md"))
screens = {}
try:
    from PIL import Image  # noqa: F401
    browser = shutil.which("chromium-headless-shell") or shutil.which("chromium")
    have_chromium = browser is not None and shutil.which("mdbook") is not None
except ImportError:
    have_chromium = False

if have_chromium:
    from PIL import Image
    with tempfile.TemporaryDirectory() as tmp:
        book = pathlib.Path(tmp) / "docs"
        shutil.copytree("docs", book, ignore=shutil.ignore_patterns("book"))
        for ch in chapters:
            p = book / "src" / ch.name
            p.write_text(main_line(p.read_text()))
        subprocess.run(["mdbook", "build", str(book)], check=True, capture_output=True)
        for ch in chapters:
            page = book / "book" / ch.with_suffix(".html").name
            shot = pathlib.Path(tmp) / (ch.stem + ".png")
            subprocess.run([browser, "--headless", "--no-sandbox", "--disable-gpu", "--hide-scrollbars",
                            "--disable-background-networking", "--disable-component-update",
                            "--disable-sync", "--no-first-run", f"--user-data-dir={tmp}/profile",
                            "--window-size=1200,30000", f"--screenshot={shot}", page.as_uri()],
                           check=True, capture_output=True, timeout=180)
            im = Image.open(shot).convert("L")
            w, h = im.size
            px = im.load()
            # The content column, right of the sidebar; the last row with any ink.
            last = next((y for y in range(h - 1, 0, -1) if min(px[x, y] for x in range(320, w - 20, 4)) < 200), 0)
            screens[ch.name] = last / 1000
    how = "rendered height in headless Chromium"
else:
    for ch in chapters:
        # Answers folded under <details> take one line on the page until opened.
        text = re.sub(r"<details>.*?</details>", "Answers", main_line(ch.read_text()), flags=re.S)
        screens[ch.name] = len(text.split()) / WORDS_PER_SCREEN
    how = f"word count at {WORDS_PER_SCREEN} words per screen (no Chromium or Pillow)"

print(f"book: main lines, by {how}; budget {budget} screens")
over = False
for name, n in screens.items():
    flag = "  OVER" if n > budget else ""
    over |= n > budget
    print(f"  {name}: {n:.1f} screens{flag}")
sys.exit(1 if over else 0)
