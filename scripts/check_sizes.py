#!/usr/bin/env python3
"""Reports the files over 800 lines and the functions over 150 lines in src/, include/ and apps/
(STYLE.md's limits; issue 22's acceptance). Exit 1 if there is any.

Functions are found by brace matching on the source with comments and string literals blanked
out: a `{` whose preceding text ends in `)` (optionally const, noexcept, override, a trailing
return type) and that is not a control statement's opens a function; lambdas and local blocks
count in the function around them. A heuristic, not a parser: it reads the tree's style.
Usage: scripts/check_sizes.py [ROOT]   (default: the current directory)
"""
import pathlib
import re
import sys

MAX_FILE, MAX_FUNCTION = 800, 150


def blank_comments_and_strings(src):
    out, i, n = [], 0, len(src)
    while i < n:
        if src.startswith('//', i):
            j = src.find('\n', i)
            i = n if j < 0 else j
        elif src.startswith('/*', i):
            j = src.find('*/', i + 2)
            j = n if j < 0 else j + 2
            out.append('\n' * src.count('\n', i, j))
            i = j
        elif src.startswith('R"', i) and re.match(r'R"([^(\s]*)\(', src[i:]):
            d = re.match(r'R"([^(\s]*)\(', src[i:]).group(1)
            j = src.find(')' + d + '"', i)
            j = n if j < 0 else j + len(d) + 2
            out.append('""' + '\n' * src.count('\n', i, j))
            i = j
        elif src[i] in '"\'':
            q, j = src[i], i + 1
            while j < n and src[j] != q:
                j += 2 if src[j] == '\\' else 1
            out.append(q + q)
            i = j + 1
        else:
            out.append(src[i])
            i += 1
    return ''.join(out)


def offenders(root):
    for path in sorted(p for d in ('src', 'include', 'apps') for p in (root / d).rglob('*')
                       if p.suffix in ('.cpp', '.hpp', '.h', '.cc')):
        src = path.read_text()
        lines = src.count('\n')
        if lines > MAX_FILE:
            yield f'{path}: file of {lines} lines (limit {MAX_FILE})'
        code, stack, line = blank_comments_and_strings(src), [], 1
        for i, ch in enumerate(code):
            if ch == '\n':
                line += 1
            elif ch == '{':
                before = code[max(0, i - 300):i].rstrip()
                last = before.split('\n')[-1]
                opens = (re.search(r'\)\s*(const|noexcept|override|final|->\s*[\w:<>,\s&*]+|\s)*$',
                                   before) is not None and
                         re.search(r'\b(if|for|while|switch|catch)\s*\(.*\)\s*$', last) is None)
                stack.append((opens and not any(f for f, _ in stack), line))
            elif ch == '}' and stack:
                is_function, first = stack.pop()
                if is_function and line - first + 1 > MAX_FUNCTION:
                    yield (f'{path}:{first}: function of {line - first + 1} lines '
                           f'(limit {MAX_FUNCTION})')


if __name__ == '__main__':
    found = list(offenders(pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else '.')))
    print('\n'.join(found) if found else 'no file or function over the limits')
    sys.exit(1 if found else 0)
