#!/usr/bin/env python3
"""check_params.py VH... PARAMS_HPP: every `localparam ... BS_FOO_BAR = value;` and every
`` `define BS_FOO_BAR value`` (a macro with a value, e.g. the widths of bs_widths.vh) in the
RTL headers must appear in the C++ header as `kFooBar = value` with the same value."""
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


def rtl_constants(vh, bad):
    """The BS_* localparams and valued `define macros of one RTL header: {name: value}."""
    text = open(vh).read()
    found = {}
    for m in re.finditer(r"localparam\s+(?:\[[^\]]*\]\s*|integer\s+)?BS_(\w+)\s*=\s*([^;]+);",
                         text):
        found[m.group(1)] = m.group(2)
    # a macro with a value on its line (the include guard has none); `// ...` is a comment
    for m in re.finditer(r"^[ \t]*`define[ \t]+BS_(\w+)[ \t]+([^\s/][^\n]*?)[ \t]*(?://[^\n]*)?$",
                         text, re.M):
        found[m.group(1)] = m.group(2)
    values = {}
    for name, text_value in found.items():
        try:
            values[name] = vlog_value(text_value)
        except ValueError:
            print(f"{vh}: BS_{name} = {text_value.strip()} is not a plain number")
            bad.append(name)
    return values


def main():
    if len(sys.argv) < 3:
        print(__doc__)
        return 2
    vhs, hpp = sys.argv[1:-1], sys.argv[-1]
    bad = []
    rtl = {}
    for vh in vhs:
        for name, value in rtl_constants(vh, bad).items():
            if name in rtl:
                print(f"BS_{name} defined twice (again in {vh})")
                bad.append(name)
            rtl[name] = value
    cpp = {}
    for m in re.finditer(r"inline constexpr [\w:]+ (k\w+)\s*=\s*([^;]+);", open(hpp).read()):
        try:
            cpp[m.group(1)] = cpp_value(m.group(2))
        except ValueError:
            pass
    for name, value in rtl.items():
        key = camel(name)
        if key not in cpp:
            print(f"missing in {hpp}: {key} (BS_{name} = {value:#x})")
            bad.append(name)
        elif cpp[key] != value:
            print(f"differs: BS_{name} = {value:#x} but {key} = {cpp[key]:#x}")
            bad.append(name)
    if not rtl:
        print("no localparams or macros found")
        return 1
    print(f"{len(rtl)} constants checked, {len(bad)} problems")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
