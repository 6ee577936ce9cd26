#!/usr/bin/env python3
"""Dependencies as declared = dependencies as included = DESIGN.md's layering.

Usage: check_deps.py [--root DIR] [--design DESIGN.md]
(ctest runs it as deps.check; exit 0: no difference, 1: differences listed; without DESIGN.md
its module table is not compared, everything else is)

Reads three graphs and fails (exit 1, one line per difference) unless they agree:

1. Declared: every `mocca_module(NAME DEPS a b ... PRIVATE_DEPS c ...)` line of CMakeLists.txt.
   DEPS are PUBLIC links (INTERFACE for a header-only module, one without src/NAME/*.cpp),
   PRIVATE_DEPS private ones.
2. Included: every `#include "mocca/X/..."` of include/mocca/NAME/ (the module's public headers)
   and src/NAME/ (its sources and private headers), and every external header of a known package
   (<mujoco/...>, <EGL/...>, <coin/...>, <yaml-cpp/...>, <nlohmann/...>, <Eigen/...>, <openssl/...>).
3. Layering: DESIGN.md's rule "a module may include only modules below it in this data flow
   (robot and contact at the bottom, scenario and apps at the top)", with the data flow of its
   diagram (contact plan -> centroidal planner -> feedback -> motion -> whole-body controller ->
   simulated world) and its prose for qp, io and the video renderer: LAYERS and RULES below. The
   module table of DESIGN.md is a list, not an order (io, a leaf, is its last row); the script
   checks that every module it names has a place here, so a new module must be placed.

The rules checked, per module M:
- M declares module X (DEPS or PRIVATE_DEPS) iff M includes a header of X. A header-only module
  counts like any other: including it needs the declared edge (CMake's include directories are
  shared, so nothing else would catch a missing one); a link that nothing includes is an error.
- X is PUBLIC (DEPS) iff a public header of M includes X: a dependency only sources use is
  PRIVATE_DEPS, so that it does not leak to M's users. A header-only module has no PRIVATE_DEPS.
- An external package M declares is included by M (no package dragged in unused), and each
  package M includes is reachable: declared by M, or PUBLIC through M's PUBLIC module chain.
- M includes only modules that the layering allows (lower layers, or a leaf).
The command-line tool (apps/mocca) may include any module; its link line must name each module
it includes (transitive links through other modules are allowed for it).
"""
import argparse
import os
import re
import sys

# External packages: the header prefix each CMake target provides.
PACKAGES = {
    "mujoco/": "mujoco::mujoco",
    "EGL/": "PkgConfig::EGL",
    "coin/": "PkgConfig::IPOPT",
    "yaml-cpp/": "yaml-cpp",
    "nlohmann/": "nlohmann_json::nlohmann_json",
    "Eigen/": "Eigen3::Eigen",
    "openssl/": "OpenSSL::Crypto",
}

# The layers of DESIGN.md's data flow, bottom first: a module may include modules of lower layers
# only (and the leaves of RULES). robot and contact share the bottom layer and do not include each
# other.
LAYERS = [
    {"robot", "contact"},
    {"centroidal"},
    {"feedback"},
    {"motion"},
    {"wbc"},
    {"sim"},
    {"scenario"},
]

# DESIGN.md's prose, for the modules outside the data flow:
# - common: not in the table; error types, paths, YAML helpers and small math shared by all: the
#   bottom, including no other module; every module may include it (qp aside).
# - qp: "depends on Eigen alone": no mocca module at all; every module above robot may use it.
# - io: "the plain writers (CSV, JSON, plots) are a leaf that any module may use and that uses
#   none of them": it may include common only, and every module may include it.
# - video: "the video renderer (MuJoCo + EGL) is its own library": it may include io and common;
#   only scenario (and the CLI) use it.
# - qpfile: the HQP problem file (JSON) reader and writer, next to qp: qp, io and common; no
#   product module uses it (the CLI and the tests do).
# - testing: test fixtures (random problems, the reference cascade, the fuzzer): qp, qpfile and
#   common; no product module includes it (tests, benchmarks and the CLI do).
RULES = {
    "common": {"may_include": set(), "leaf": True},
    "qp": {"may_include": set(), "leaf": True},
    "io": {"may_include": {"common"}, "leaf": True},
    "video": {"may_include": {"io", "common"}, "used_by": {"scenario"}},
    "qpfile": {"may_include": {"qp", "io", "common"}, "used_by": set()},
    "testing": {"may_include": {"qp", "qpfile", "common"}, "used_by": set()},
}

INCLUDE_RE = re.compile(r'^\s*#\s*include\s*([<"])([^>"]+)[>"]', re.M)


def design_order(path):
    """Module names of DESIGN.md's module table, top to bottom."""
    order = []
    in_modules = False
    with open(path, encoding="utf-8") as f:
        for line in f:
            if line.startswith("## "):
                in_modules = line.strip() == "## Modules (one folder each, one namespace each)" or \
                    line.startswith("## Modules")
                continue
            m = re.match(r"^\|\s*`([a-z_/]+)`", line)
            if in_modules and m:
                order.append(m.group(1))
    return order


def declared_modules(cmake_path):
    """{module: {"public": [...], "private": [...]}} from the mocca_module(...) lines."""
    text = open(cmake_path, encoding="utf-8").read()
    out = {}
    for m in re.finditer(r"^mocca_module\(([^)]*)\)", text, re.M):
        words = m.group(1).split()
        name, public, private, cur = words[0], [], [], None
        for w in words[1:]:
            if w in ("DEPS", "PRIVATE_DEPS"):
                cur = public if w == "DEPS" else private
            elif cur is not None:
                cur.append(w)
        out[name] = {"public": public, "private": private}
    return out


def app_links(cmake_path):
    text = open(cmake_path, encoding="utf-8").read()
    m = re.search(r"target_link_libraries\(mocca\s+PRIVATE([^)]*)\)", text)
    return m.group(1).split() if m else []


def includes_of(paths):
    """(mocca modules, external packages) included by the files under paths."""
    mods, pkgs = set(), set()
    for root in paths:
        if not os.path.isdir(root):
            continue
        for dirpath, _, files in os.walk(root):
            for fn in files:
                if not fn.endswith((".cpp", ".hpp", ".h")):
                    continue
                text = open(os.path.join(dirpath, fn), encoding="utf-8").read()
                for kind, inc in INCLUDE_RE.findall(text):
                    if inc.startswith("mocca/") and inc.count("/") >= 2:
                        mods.add(inc.split("/")[1])
                    for prefix, target in PACKAGES.items():
                        if inc.startswith(prefix):
                            pkgs.add(target)
    return mods, pkgs


def mod_name(target):
    return target[len("mocca_"):] if target.startswith("mocca_") else None


def layer_of(name):
    for i, layer in enumerate(LAYERS):
        if name in layer:
            return i
    return None


def allowed(user, used):
    """Whether module `user` may include module `used` under DESIGN.md's layering."""
    rule_user = RULES.get(user, {})
    rule_used = RULES.get(used, {})
    if "may_include" in rule_user:
        return used in rule_user["may_include"]
    if "used_by" in rule_used:
        return user in rule_used["used_by"]
    if rule_used.get("leaf"):
        return True
    lu, ld = layer_of(user), layer_of(used)
    return lu is not None and ld is not None and ld < lu


def check(root, design):
    errors = []
    cmake = os.path.join(root, "CMakeLists.txt")
    decl = declared_modules(cmake)
    # Without DESIGN.md (a clone without ../shared) the module table is not compared; the links,
    # the includes and the layering (LAYERS and RULES above) still are.
    table = [m for m in design_order(design) if m != "apps/mocca"] if design else []
    if design and not table:
        errors.append(f"{design}: no module table found")
    for name in table:
        if name not in decl:
            errors.append(f"DESIGN.md names module {name}, CMakeLists.txt has no mocca_module({name})")
        if layer_of(name) is None and name not in RULES:
            errors.append(f"DESIGN.md names module {name}, which check_deps.py does not place")
    for name in decl:
        if layer_of(name) is None and name not in RULES:
            errors.append(f"mocca_module({name}) has no place in check_deps.py's LAYERS or RULES")

    header_inc, all_inc, pkg_inc, pkg_header_inc = {}, {}, {}, {}
    for name in decl:
        h_mods, h_pkgs = includes_of([os.path.join(root, "include", "mocca", name)])
        s_mods, s_pkgs = includes_of([os.path.join(root, "src", name)])
        header_inc[name] = h_mods - {name}
        all_inc[name] = (h_mods | s_mods) - {name}
        pkg_inc[name] = h_pkgs | s_pkgs
        pkg_header_inc[name] = h_pkgs

    def public_closure(name, seen=None):
        """Packages and modules visible to a user of `name` through PUBLIC links."""
        seen = set() if seen is None else seen
        out = set()
        for t in decl.get(name, {}).get("public", []):
            out.add(t)
            m = mod_name(t)
            if m and m in decl and m not in seen:
                seen.add(m)
                out |= public_closure(m, seen)
        return out

    for name, d in decl.items():
        header_only = not any(f.endswith(".cpp") for f in os.listdir(os.path.join(root, "src", name))) \
            if os.path.isdir(os.path.join(root, "src", name)) else True
        pub_mods = {mod_name(t) for t in d["public"] if mod_name(t)}
        priv_mods = {mod_name(t) for t in d["private"] if mod_name(t)}
        where = f"mocca_module({name})"
        if header_only and d["private"]:
            errors.append(f"{where}: header-only (INTERFACE) module with PRIVATE_DEPS {d['private']}")
        for m in sorted(pub_mods | priv_mods):
            if m not in decl:
                errors.append(f"{where}: links mocca_{m}, which is not a module")
            elif m not in all_inc[name]:
                errors.append(f"{where}: links mocca_{m} but includes none of its headers")
        for m in sorted(all_inc[name]):
            if m not in pub_mods | priv_mods:
                errors.append(f"{where}: includes mocca/{m}/ without declaring mocca_{m}")
            elif m in header_inc[name] and m not in pub_mods:
                errors.append(f"{where}: its public headers include mocca/{m}/: mocca_{m} must be DEPS (PUBLIC), not PRIVATE_DEPS")
            elif m not in header_inc[name] and m in pub_mods and not header_only:
                errors.append(f"{where}: only its sources include mocca/{m}/: mocca_{m} belongs in PRIVATE_DEPS")
            if m in decl and not allowed(name, m):
                errors.append(f"{where}: includes mocca/{m}/, which DESIGN.md's layering does not allow")
        pub_pkgs = {t for t in d["public"] if not mod_name(t)}
        priv_pkgs = {t for t in d["private"] if not mod_name(t)}
        for p in sorted(pub_pkgs | priv_pkgs):
            if p not in pkg_inc[name]:
                errors.append(f"{where}: links {p} but includes none of its headers")
            elif p in priv_pkgs and p in pkg_header_inc[name]:
                errors.append(f"{where}: its public headers include {p}'s headers: it must be DEPS")
        visible = pub_pkgs | priv_pkgs | public_closure(name)
        for m in pub_mods | priv_mods:
            visible |= public_closure(m) | {f"mocca_{m}"}
        for p in sorted(pkg_inc[name]):
            if p not in visible:
                errors.append(f"{where}: includes {p}'s headers without declaring it (nor getting it PUBLIC from a module it links)")

    # The command-line tool: every module it includes is on its link line.
    app_mods, _ = includes_of([os.path.join(root, "apps", "mocca")])
    links = {mod_name(t) for t in app_links(cmake) if mod_name(t)}
    for m in sorted(app_mods - links):
        errors.append(f"apps/mocca: includes mocca/{m}/ but does not link mocca_{m}")
    return errors


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--root", default=os.path.dirname(here))
    ap.add_argument("--design", default=None,
                    help="DESIGN.md (default: ROOT/../shared/DESIGN.md, else ROOT/DESIGN.md)")
    a = ap.parse_args()
    design = a.design
    if design is None:
        for cand in (os.path.join(a.root, "..", "shared", "DESIGN.md"),
                     os.path.join(a.root, "DESIGN.md")):
            if os.path.exists(cand):
                design = cand
                break
    if design is None:
        print("check_deps: DESIGN.md not found (../shared absent; pass --design): its module "
              "table is not compared", file=sys.stderr)
    errors = check(a.root, design)
    for e in errors:
        print(e)
    against = os.path.relpath(design, a.root) if design else "the layering (DESIGN.md absent)"
    print(f"check_deps: {len(errors)} difference(s) between CMakeLists.txt, the includes and "
          f"{against}")
    return 1 if errors else 0


if __name__ == "__main__":
    sys.exit(main())
