#!/usr/bin/env python3
"""Lists the functions of C++ sources longer than a limit (lines from the
line of the opening brace's statement to the closing brace).

    python3 scripts/function_lengths.py [--limit 80] DIR_OR_FILE...

Exit status 1 when one is over the limit. A function is a brace block at
namespace or class level whose head ends with ')' (or a qualifier after it:
const, override, final, noexcept, a trailing return type or an initialiser
list); lambdas and blocks inside functions count towards their function.
Comments, strings and character literals are skipped. Good enough for this
codebase's style (clang-format, one statement per line); not a C++ parser.
"""
import os
import re
import sys


def strip(text):
    """The source with comments, strings and chars blanked (newlines kept)."""
    out = []
    i, n = 0, len(text)
    while i < n:
        c = text[i]
        if text.startswith('//', i):
            j = text.find('\n', i)
            j = n if j < 0 else j
            out.append(' ' * (j - i))
            i = j
        elif text.startswith('/*', i):
            j = text.find('*/', i + 2)
            j = n if j < 0 else j + 2
            out.append(re.sub(r'[^\n]', ' ', text[i:j]))
            i = j
        elif text.startswith('R"', i):
            m = re.match(r'R"([^(]*)\(', text[i:])
            end = ')' + m.group(1) + '"'
            j = text.find(end, i)
            j = n if j < 0 else j + len(end)
            out.append(re.sub(r'[^\n]', ' ', text[i:j]))
            i = j
        elif c in '"\'':
            j = i + 1
            while j < n and text[j] != c:
                j += 2 if text[j] == '\\' else 1
            j += 1
            out.append(re.sub(r'[^\n]', ' ', text[i:j]))
            i = j
        else:
            out.append(c)
            i += 1
    return ''.join(out)


HEAD_END = re.compile(r'\)\s*(const|override|final|noexcept|mutable|->[^{;]*|:[^{;]*|\s)*$')


def functions(path):
    text = strip(open(path, encoding='utf-8').read())
    stack = []  # (kind, start line, name)
    line = 1
    last_stmt_end = 0
    found = []
    for i, c in enumerate(text):
        if c == '\n':
            line += 1
        elif c == '{':
            head = text[last_stmt_end:i].strip()
            inside_function = any(k == 'function' for k, _, _ in stack)
            if inside_function:
                kind = 'block'
            elif HEAD_END.search(head) and not re.match(r'^(namespace|class|struct|enum|union)\b', head.split('\n')[-1].strip()) \
                    and not re.search(r'\b(namespace|class|struct|enum|union)\b[^()]*$', head):
                kind = 'function'
            else:
                kind = 'scope'
            start = line - head.count('\n')
            name = re.sub(r'\s+', ' ', head)[-100:]
            stack.append((kind, start, name))
            last_stmt_end = i + 1
        elif c == '}':
            if stack:
                kind, start, name = stack.pop()
                if kind == 'function':
                    found.append((line - start + 1, start, name))
            last_stmt_end = i + 1
        elif c == ';':
            last_stmt_end = i + 1
    return found


def main(argv):
    limit = 80
    paths = []
    args = iter(argv)
    for a in args:
        if a == '--limit':
            limit = int(next(args))
        else:
            paths.append(a)
    over = []
    for p in paths:
        files = [p] if os.path.isfile(p) else [
            os.path.join(d, f) for d, _, fs in os.walk(p) for f in fs if f.endswith(('.cc', '.h'))]
        for f in sorted(files):
            for length, start, name in functions(f):
                if length > limit:
                    over.append((length, f, start, name))
    for length, f, start, name in sorted(over, reverse=True):
        print(f'{f}:{start}: {length} lines: {name}')
    return 1 if over else 0


if __name__ == '__main__':
    sys.exit(main(sys.argv[1:]))
