#!/usr/bin/env python3
"""Checks that ros2/mapunc_msgs/msg/*.msg stay equivalent to idl/*.idl.

Equivalent means a ROS 2 node built from the .msg files decodes, byte for byte,
what mapunc's services publish under `dds.naming: ros2`:
  - one .msg per IDL struct, listed in the package's CMakeLists.txt;
  - the same fields in the same order with the same types: IDL primitive ->
    rosidl primitive (float -> float32, double -> float64, boolean -> bool,
    octet -> uint8), string<N> -> string<=N, sequence<T, N> -> T[<=N], nested
    structs by name;
  - an IDL enum field -> an int32 field (an enum is 4 bytes in CDR; a uint8
    field would be 1 byte and shift every later field), with one int32 constant
    per enumerator, of the same name and value, and no other constants;
  - the package is named after the IDL module ("mapunc"), so rosidl's DDS type
    names are mapunc::msg::dds_::<Type>_, the names the services register.

Usage: msg_equivalence_test.py REPO_ROOT            check the repository
       msg_equivalence_test.py REPO_ROOT --self-test  check that the checker
                                                      catches broken .msg files
Only the Python standard library is used.
"""
import glob
import os
import re
import sys

IDL_TO_ROS = {
    "boolean": "bool", "octet": "uint8", "char": "char",
    "int8": "int8", "uint8": "uint8", "int16": "int16", "uint16": "uint16",
    "int32": "int32", "uint32": "uint32", "int64": "int64", "uint64": "uint64",
    "short": "int16", "unsigned short": "uint16", "long": "int32",
    "unsigned long": "uint32", "long long": "int64", "unsigned long long": "uint64",
    "float": "float32", "double": "float64",
}
ROS_PRIMITIVES = {"bool", "byte", "char", "int8", "uint8", "int16", "uint16", "int32", "uint32",
                  "int64", "uint64", "float32", "float64", "string", "wstring"}


class Type:
    """A field type: base (rosidl spelling, or a struct/enum name), string bound,
    sequence (None: not one; 0: unbounded; N: bounded; -N: fixed array of N)."""

    def __init__(self, base, string_bound=None, sequence=None, enum=None):
        self.base, self.string_bound, self.sequence, self.enum = base, string_bound, sequence, enum

    def key(self):
        return (self.base, self.string_bound, self.sequence)

    def __repr__(self):
        s = self.base + ("<=%d" % self.string_bound if self.string_bound else "")
        if self.sequence is None:
            return s
        if self.sequence == 0:
            return s + "[]"
        return s + ("[<=%d]" % self.sequence if self.sequence > 0 else "[%d]" % -self.sequence)


# --- IDL ---------------------------------------------------------------------

def strip_idl(text):
    text = re.sub(r"/\*.*?\*/", " ", text, flags=re.S)
    text = re.sub(r"//[^\n]*", " ", text)
    text = re.sub(r"^\s*#[^\n]*", " ", text, flags=re.M)  # preprocessor
    text = re.sub(r"@\w+(\([^)]*\))?", " ", text)       # annotations
    return text


def parse_idl_type(t, enums):
    t = " ".join(t.split())
    m = re.fullmatch(r"sequence\s*<\s*(.+?)\s*(?:,\s*(\d+))?\s*>", t)
    if m:
        inner = parse_idl_type(m.group(1), enums)
        if inner.sequence is not None:
            raise ValueError("nested sequences have no .msg form: " + t)
        inner.sequence = int(m.group(2)) if m.group(2) else 0
        return inner
    m = re.fullmatch(r"string\s*(?:<\s*(\d+)\s*>)?", t)
    if m:
        return Type("string", int(m.group(1)) if m.group(1) else None)
    if t in IDL_TO_ROS:
        return Type(IDL_TO_ROS[t])
    name = t.split("::")[-1]
    if name in enums:
        return Type("int32", enum=name)
    return Type(name)


def parse_idl(files):
    """Returns (modules, structs: name -> [(field, Type)], enums: name -> [enumerator])."""
    text = "\n".join(strip_idl(open(f).read()) for f in files)
    enums = {}
    for m in re.finditer(r"\benum\s+(\w+)\s*\{([^}]*)\}", text):
        enums[m.group(1)] = [e.strip() for e in m.group(2).split(",") if e.strip()]
        for e in enums[m.group(1)]:
            if "=" in e:
                raise ValueError("enumerator with an explicit value is not handled: " + e)
    modules = set()
    for m in re.finditer(r"\bmodule\s+(\w+)\s*\{\s*module\s+(\w+)\s*\{", text):
        modules.add(m.group(1) + "::" + m.group(2))
    structs = {}
    for m in re.finditer(r"\bstruct\s+(\w+)\s*\{(.*?)\}\s*;", text, flags=re.S):
        fields = []
        for decl in m.group(2).split(";"):
            decl = " ".join(decl.split())
            if not decl:
                continue
            fm = re.fullmatch(r"(.+?)\s+(\w+)(\s*\[\s*(\d+)\s*\])?", decl)
            if not fm:
                raise ValueError("cannot parse IDL member '%s' of %s" % (decl, m.group(1)))
            ft = parse_idl_type(fm.group(1), enums)
            if fm.group(4):
                ft.sequence = -int(fm.group(4))
            fields.append((fm.group(2), ft))
        structs[m.group(1)] = fields
    return modules, structs, enums


# --- .msg --------------------------------------------------------------------

def parse_msg_type(t):
    m = re.fullmatch(r"([\w/]+?)(?:<=(\d+))?(?:\[(<=)?(\d*)\])?", t)
    if not m:
        raise ValueError("cannot parse .msg type '%s'" % t)
    base, sbound, le, n = m.groups()
    if "/" in base:
        base = base.split("/")[-1]
    if base == "byte":
        base = "uint8"  # one octet on the wire either way
    if sbound and base not in ("string", "wstring"):
        raise ValueError("'<=' bound on a non-string type: " + t)
    seq = None
    if t.endswith("]"):
        seq = 0 if n == "" else (int(n) if le else -int(n))
    return Type(base, int(sbound) if sbound else None, seq)


def parse_msg(text):
    """Returns (fields [(name, Type)], constants [(name, type, value)])."""
    fields, constants = [], []
    for raw in text.split("\n"):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        m = re.fullmatch(r"(\S+)\s+([A-Z][A-Z0-9_]*)\s*=\s*(\S+)", line)
        if m:
            constants.append((m.group(2), m.group(1), int(m.group(3), 0)))
            continue
        m = re.fullmatch(r"(\S+)\s+([a-z][a-z0-9_]*)(\s+.*)?", line)
        if not m:
            raise ValueError("cannot parse .msg line '%s'" % raw)
        if m.group(3):
            raise ValueError("default values are not part of the IDL: '%s'" % raw)
        name = m.group(2)
        if name.endswith("_") or "__" in name:
            raise ValueError("rosidl refuses the field name '%s'" % name)
        fields.append((name, parse_msg_type(m.group(1))))
    return fields, constants


# --- comparison ----------------------------------------------------------------

def compare_struct(name, idl_fields, enums, msg_fields, msg_constants):
    errors = []
    idl_names = [f for f, _ in idl_fields]
    msg_names = [f for f, _ in msg_fields]
    if idl_names != msg_names:
        errors.append("%s: fields differ: IDL %s, .msg %s" % (name, idl_names, msg_names))
        return errors
    wanted_constants = []
    for (fname, it), (_, mt) in zip(idl_fields, msg_fields):
        if it.key() != mt.key():
            errors.append("%s.%s: IDL %r, .msg %r" % (name, fname, it, mt))
        if it.enum and it.enum not in [c for c, _ in wanted_constants]:
            wanted_constants.append((it.enum, [(e, "int32", i) for i, e in
                                               enumerate(enums[it.enum])]))
    want = [c for _, cs in wanted_constants for c in cs]
    if sorted(want) != sorted(msg_constants):
        errors.append("%s: constants %s, expected %s (one int32 per enumerator of %s)" %
                      (name, msg_constants, want, [e for e, _ in wanted_constants] or "none"))
    return errors


def check(root, msg_texts=None):
    """Every difference between idl/ and ros2/mapunc_msgs, as messages."""
    errors = []
    idl_files = sorted(glob.glob(os.path.join(root, "idl", "*.idl")))
    if not idl_files:
        return ["no IDL files under %s/idl" % root]
    modules, structs, enums = parse_idl(idl_files)
    pkg_dir = os.path.join(root, "ros2", "mapunc_msgs")
    if msg_texts is None:
        msg_texts = {os.path.basename(p)[:-4]: open(p).read()
                     for p in glob.glob(os.path.join(pkg_dir, "msg", "*.msg"))}
    package = re.search(r"<name>\s*([^<\s]+)\s*</name>", open(os.path.join(pkg_dir,
                                                                           "package.xml")).read())
    package = package.group(1) if package else None
    if modules != {"%s::msg" % package}:
        errors.append("package.xml names '%s' but the IDL modules are %s: the DDS type names "
                      "(<package>::msg::dds_::<Type>_) would not match" % (package, modules))
    project = re.search(r"project\(\s*(\w+)", open(os.path.join(pkg_dir, "CMakeLists.txt")).read())
    if not project or project.group(1) != package:
        errors.append("CMakeLists.txt project() must be the package name '%s'" % package)
    listed = set(re.findall(r"\"msg/(\w+)\.msg\"", open(os.path.join(pkg_dir,
                                                                      "CMakeLists.txt")).read()))
    if listed != set(msg_texts):
        errors.append("CMakeLists.txt lists %s, msg/ holds %s" % (sorted(listed), sorted(msg_texts)))
    if set(structs) != set(msg_texts):
        errors.append("IDL structs without .msg: %s; .msg without IDL struct: %s" %
                      (sorted(set(structs) - set(msg_texts)), sorted(set(msg_texts) - set(structs))))
    for name in sorted(set(structs) & set(msg_texts)):
        try:
            fields, constants = parse_msg(msg_texts[name])
        except ValueError as e:
            errors.append("%s.msg: %s" % (name, e))
            continue
        for fname, t in fields:
            if t.base not in ROS_PRIMITIVES and t.base not in structs:
                errors.append("%s.%s: type %s is neither a primitive nor a mapunc message" %
                              (name, fname, t.base))
        errors += compare_struct(name, structs[name], enums, fields, constants)
    return errors


def self_test(root):
    """Breaks the .msg files in the ways that matter and expects each to be caught."""
    pkg_msg = os.path.join(root, "ros2", "mapunc_msgs", "msg")
    texts = {os.path.basename(p)[:-4]: open(p).read()
             for p in glob.glob(os.path.join(pkg_msg, "*.msg"))}

    def mutated(name, old, new):
        t = dict(texts)
        assert old in t[name], (name, old)
        t[name] = t[name].replace(old, new, 1)
        return t

    swapped = dict(texts)
    lines = swapped["MapVertex"].split("\n")
    i = [k for k, l in enumerate(lines) if l.startswith("float32 x_m")][0]
    lines[i], lines[i + 1] = lines[i + 1], lines[i]
    swapped["MapVertex"] = "\n".join(lines)
    without = dict(texts)
    del without["TrajectoryPoint"]
    cases = {
        "enum as uint8 (1 byte instead of 4)": mutated("TrackedObject", "int32 object_class",
                                                       "uint8 object_class"),
        "enum constant value": mutated("ServiceHealth", "HEALTH_ERROR=2", "HEALTH_ERROR=3"),
        "enum constant missing": mutated("AgentPrediction", "int32 OBJECT_OTHER=3\n", ""),
        "string bound": mutated("CameraCalibration", "string<=32 camera_id",
                                "string<=31 camera_id"),
        "unbounded instead of bounded": mutated("ProbVectorMap", "MapElement[<=256]",
                                                "MapElement[]"),
        "sequence bound": mutated("TrajectoryMode", "TrajectoryPoint[<=80]",
                                  "TrajectoryPoint[<=81]"),
        "float32 for float64": mutated("Vector3", "float64 x", "float32 x"),
        "field order": swapped,
        "renamed field": mutated("MessageHeader", "uint32 seq", "uint32 sequence"),
        "missing message": without,
    }
    failures = []
    for what, t in cases.items():
        if not check(root, t):
            failures.append("not caught: " + what)
    return failures


def main():
    if len(sys.argv) < 2:
        print(__doc__)
        return 2
    root = sys.argv[1]
    problems = self_test(root) if "--self-test" in sys.argv[2:] else check(root)
    for p in problems:
        print("FAIL:", p)
    if not problems:
        print("ros2/mapunc_msgs matches idl/ (%s)" % ("every mutation caught" if "--self-test" in
                                                      sys.argv[2:] else "all structs"))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())
