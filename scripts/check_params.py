#!/usr/bin/env python3
"""check_params.py DEFS_VH PARAMS_HPP: every `localparam ... BS_FOO_BAR = value;` in the RTL
header must appear in the C++ header as `kFooBar = value` with the same value."""
import re
import sys


def camel(name):
    return "k" + "".join(p.capitalize() for p in name.split("_"))


def vlog_value(text):
    text = text.strip()
    m = re.fullmatch(r"(\d+)?'([hdb])([0-9A-Fa-f_]+)", text)
    if m:
        base = {"h": 16, "d": 10, "b": 2}[m.group(2)]
        return int(m.group(3).replace("_", ""), base)
    return int(text, 0)


def cpp_value(text):
    text = text.strip().rstrip("uU")
    return int(text.replace("'", ""), 0)


def main():
    vh, hpp = sys.argv[1], sys.argv[2]
    rtl = {}
    for m in re.finditer(r"localparam\s+(?:\[[^\]]*\]\s*|integer\s+)?BS_(\w+)\s*=\s*([^;]+);",
                         open(vh).read()):
        rtl[m.group(1)] = vlog_value(m.group(2))
    cpp = {}
    for m in re.finditer(r"inline constexpr [\w:]+ (k\w+)\s*=\s*([^;]+);", open(hpp).read()):
        try:
            cpp[m.group(1)] = cpp_value(m.group(2))
        except ValueError:
            pass
    bad = 0
    for name, value in rtl.items():
        key = camel(name)
        if key not in cpp:
            print(f"missing in {hpp}: {key} (BS_{name} = {value:#x})")
            bad += 1
        elif cpp[key] != value:
            print(f"differs: BS_{name} = {value:#x} but {key} = {cpp[key]:#x}")
            bad += 1
    if not rtl:
        print("no localparams found")
        return 1
    print(f"{len(rtl)} constants checked, {bad} problems")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
