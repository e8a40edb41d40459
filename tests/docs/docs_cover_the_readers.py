#!/usr/bin/env python3
"""Checks that docs/ describes everything the code accepts from a user.

Every key and column the readers in io/ take (the string literals of
io/src/*.cc that are key-like words), every term of the sensor model
(geo/sensor_model.h), every measured quantity (geo/measured_quantity.h),
every file format's name (io/include), every sub-command and every
command-line option (apps/) must appear in docs/*.md as a word of its own.
Prints each one missing, with where it comes from, and exits 1.

    python3 tests/docs/docs_cover_the_readers.py SOURCE_DIR
"""
import glob
import os
import re
import sys

# Literals of io/src that are not keys or columns: fopen's modes, and a word
# of a message.
NOT_KEYS = {'rb': 'fopen mode', 'wb': 'fopen mode', 'nothing': 'a word of a message (yaml_reader.cc)'}


def read(path):
    with open(path, encoding='utf-8') as f:
        return f.read()


def wanted(src):
    """(token, where) pairs the docs must mention."""
    out = []
    for path in sorted(glob.glob(os.path.join(src, 'io', 'src', '*.cc'))):
        for token in re.findall(r'"([a-z][a-z0-9_]*)"', read(path)):
            if token not in NOT_KEYS:
                out.append((token, os.path.relpath(path, src)))
    for path in sorted(glob.glob(os.path.join(src, 'io', 'include', 'eocal', 'io', '*.h'))):
        for token in re.findall(r'"(eocal-[a-z]+)/\d+"', read(path)):
            out.append((token, os.path.relpath(path, src)))
    sensor = os.path.join(src, 'geo', 'include', 'eocal', 'geo', 'sensor_model.h')
    out += [(t, 'geo/sensor_model.h') for t in re.findall(r'\{Term::k\w+, "([a-z_0-9]+)"', read(sensor))]
    quantities = os.path.join(src, 'geo', 'include', 'eocal', 'geo', 'measured_quantity.h')
    out += [(t, 'geo/measured_quantity.h') for t in re.findall(r'\{Quantity::k\w+, "([a-z_0-9]+)"', read(quantities))]
    for path in sorted(glob.glob(os.path.join(src, 'apps', '*.cc'))):
        text = read(path)
        out += [(t, os.path.relpath(path, src)) for t in re.findall(r'"(--[a-z0-9][a-z0-9-]*)', text)]
        out += [(t, os.path.relpath(path, src)) for t in re.findall(r'add_subcommand\(\s*"([a-z]+)"', text)]
    return out


def main(argv):
    src = argv[1] if len(argv) > 1 else '.'
    docs = '\n'.join(read(p) for p in sorted(glob.glob(os.path.join(src, 'docs', '*.md'))))
    if not docs:
        print('docs: no docs/*.md under ' + src)
        return 1
    missing = {}
    for token, where in wanted(src):
        if not re.search(r'(?<![\w-])' + re.escape(token) + r'(?![\w-])', docs):
            missing.setdefault(token, set()).add(where)
    for token in sorted(missing):
        print(f'docs: {token!r} ({", ".join(sorted(missing[token]))}) is not described in docs/')
    if not missing:
        print(f'docs: all {len(set(t for t, _ in wanted(src)))} keys, columns, terms, options and commands are described')
    return 1 if missing else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv))
