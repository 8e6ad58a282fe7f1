#!/usr/bin/env python3
"""core/ speaks no API dialect: no string literal in core/*.h, core/*.cc is a JSON Pointer.

core/ names a bad input by a FieldId (core/field_id.h); api/field_paths.cc alone turns it
into the request's path. This fails, naming file, line and literal, on any string literal
in core/ that begins with "/" and a letter (a path such as "/ice/floes_m") or that is a
lone "/" (a separator a path is built with). Comments are not literals: the sources are
lexed (comments, string, raw string and character literals, digit separators) rather
than grepped, so a comment may mention a path and a literal inside a comment is no hit.

Usage: no_json_pointers_test.py CORE_DIR      (exit 0: none; 1: hits listed; 2: usage)
       no_json_pointers_test.py --self-test   (the lexer against known snippets)
"""
import pathlib
import re
import sys

POINTER = re.compile(r"^/([A-Za-z]|$)")


def string_literals(text):
    """Yields (line, content) for every string literal of C++ source `text`."""
    i, n, line = 0, len(text), 1
    while i < n:
        c = text[i]
        if c == "\n":
            line += 1
            i += 1
        elif text.startswith("//", i):
            end = text.find("\n", i)
            i = n if end < 0 else end
        elif text.startswith("/*", i):
            end = text.find("*/", i + 2)
            end = n if end < 0 else end + 2
            line += text.count("\n", i, end)
            i = end
        elif c == "R" and i + 1 < n and text[i + 1] == '"' and not _ident_before(text, i):
            # Raw string R"delim( ... )delim".
            open_paren = text.find("(", i + 2)
            delim = text[i + 2:open_paren]
            close = text.find(")" + delim + '"', open_paren + 1)
            close = n if close < 0 else close
            yield line, text[open_paren + 1:close]
            end = min(n, close + len(delim) + 2)
            line += text.count("\n", i, end)
            i = end
        elif c == '"':
            j = i + 1
            while j < n and text[j] != '"':
                j += 2 if text[j] == "\\" else 1
            yield line, text[i + 1:j]
            i = j + 1
        elif c == "'":
            if i > 0 and text[i - 1].isalnum():
                i += 1  # a digit separator (4'000'000), not a character literal
                continue
            j = i + 1
            while j < n and text[j] != "'":
                j += 2 if text[j] == "\\" else 1
            i = j + 1
        else:
            i += 1


def _ident_before(text, i):
    # R" starts a raw string only as a prefix (R, uR, u8R, LR), not inside a name (fooR").
    k = i - 1
    while k >= 0 and text[k] in "uU8L":
        k -= 1
    return k >= 0 and (text[k].isalnum() or text[k] == "_")


def hits(path):
    text = path.read_text(encoding="utf-8")
    return [(line, lit) for line, lit in string_literals(text) if POINTER.match(lit)]


def self_test():
    sample = '\n'.join([
        'const char* a = "/ice/floes_m";          // hit',
        'std::string b = x + "/" + y;             // hit: a separator',
        '// "/in/a/comment" is no literal',
        '/* "/nor/here" */ int n = 4\'000\'000;',
        'char c = \'"\'; const char* d = "a/b";  // no hit: not at the start',
        'const char* e = "\\"/quoted\\"";        // no hit: starts with a quote',
        'auto f = R"x(/raw/path)x";               // hit',
        'double g = 1.0 / 2.0; const char* h = "/2";  // no hit: a digit',
    ])
    found = [(line, lit) for line, lit in string_literals(sample) if POINTER.match(lit)]
    want = [(1, "/ice/floes_m"), (2, "/"), (7, "/raw/path")]
    if found != want:
        print(f"self-test failed: found {found}, want {want}")
        return 1
    print("self-test passed")
    return 0


def main(argv):
    if len(argv) == 2 and argv[1] == "--self-test":
        return self_test()
    if len(argv) != 2:
        print(__doc__)
        return 2
    core = pathlib.Path(argv[1])
    files = sorted(list(core.glob("*.h")) + list(core.glob("*.cc")))
    if not files:
        print(f"no sources in {core}")
        return 2
    bad = [(f, line, lit) for f in files for line, lit in hits(f)]
    for f, line, lit in bad:
        print(f'{f}:{line}: JSON Pointer literal "{lit}": name a FieldId '
              "(core/field_id.h) and map it in api/field_paths.cc")
    if bad:
        print(f"{len(bad)} JSON Pointer literal(s) in core/")
        return 1
    print(f"no JSON Pointer literal in {len(files)} files of {core}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
