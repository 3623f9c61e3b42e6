#!/usr/bin/python3
"""Oracle for tests/recognition/test_pattern_differential.cpp: Python's re as an independent engine.

Usage: re_oracle.py IN OUT. Each line of IN is "<regex>\t<subject>" (the subject may be empty); OUT
gets one line per input line, "1" when re.fullmatch(regex, subject) matches, else "0". Exit status 0
on success, 2 on bad usage or a regex re rejects (message on stderr).
"""
import re
import sys


def main(argv):
    if len(argv) != 3:
        print("usage: re_oracle.py IN OUT", file=sys.stderr)
        return 2
    compiled = {}
    results = []
    with open(argv[1], encoding="ascii") as lines:
        for number, line in enumerate(lines, 1):
            line = line.rstrip("\n")
            regex, tab, subject = line.partition("\t")
            if not tab:
                print(f"{argv[1]}:{number}: expected <regex>TAB<subject>", file=sys.stderr)
                return 2
            if regex not in compiled:
                try:
                    compiled[regex] = re.compile(regex)
                except re.error as error:
                    print(f"{argv[1]}:{number}: re rejects {regex!r}: {error}", file=sys.stderr)
                    return 2
            results.append("1" if compiled[regex].fullmatch(subject) else "0")
    with open(argv[2], "w", encoding="ascii") as out:
        out.write("\n".join(results))
        out.write("\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
