"""Tests of scripts/import-graph.py on tiny synthetic crates.

Run from the repository root: python3 -m unittest scripts/test_import_graph.py
"""
import importlib.util
import io
import os
import tempfile
import textwrap
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
_spec = importlib.util.spec_from_file_location("import_graph", os.path.join(HERE, "import-graph.py"))
ig = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(ig)


class CrateTest(unittest.TestCase):
    def setUp(self):
        self._tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self._tmp.cleanup)

    def write(self, name, files):
        """Writes files {relative path under src/: text} of crate `name`; returns its src dir."""
        src = os.path.join(self._tmp.name, name, "src")
        for rel, text in files.items():
            path = os.path.join(src, rel)
            os.makedirs(os.path.dirname(path), exist_ok=True)
            with open(path, "w", encoding="utf-8") as f:
                f.write(textwrap.dedent(text))
        return src

    def graph(self, files, name="demo", externs=None):
        crate = ig.Crate(self.write(name, files), name, externs)
        return ig.Graph(crate)

    def edges(self, graph):
        return {(a, b): set(names) for (a, b), names in graph.edges.items()}


class Cycles(CrateTest):
    def test_two_file_cycle(self):
        g = self.graph({
            "lib.rs": "mod a;\nmod b;\n",
            "a.rs": "use crate::b::B;\npub struct A;\n",
            "b.rs": "pub struct B;\nfn make() -> crate::a::A { crate::a::A }\n",
        })
        self.assertEqual(g.cycles(), [["a.rs", "b.rs"]])
        self.assertEqual(self.edges(g), {("a.rs", "b.rs"): {"B"}, ("b.rs", "a.rs"): {"A"}})

    def test_parent_declaring_child_is_no_cycle(self):
        g = self.graph({
            "lib.rs": "pub mod m;\n",
            "m/mod.rs": "mod c;\npub use c::C;\npub struct P;\n",
            "m/c.rs": "use super::P;\npub struct C(P);\n",
        })
        self.assertEqual(g.cycles(), [])
        self.assertEqual(self.edges(g), {("m/c.rs", "m/mod.rs"): {"P"}})


class Resolution(CrateTest):
    def test_reexport_followed_to_defining_file(self):
        g = self.graph({
            "lib.rs": "pub mod task;\npub use task::Wall;\n",
            "task/mod.rs": "mod wall;\npub mod sim;\npub mod other;\npub(crate) use wall::Wall;\n",
            "task/wall.rs": "pub struct Wall;\n",
            "task/sim.rs": "use super::Wall;\n",
            "task/other.rs": "fn f(_: crate::Wall) {}\n",
        })
        self.assertEqual(self.edges(g), {
            ("task/sim.rs", "task/wall.rs"): {"Wall"},
            ("task/other.rs", "task/wall.rs"): {"Wall"},
        })

    def test_reexport_that_cannot_be_followed_stays_on_mod_rs(self):
        g = self.graph({
            "lib.rs": "pub mod m;\n",
            "m/mod.rs": "pub mod x;\npub use nalgebra::Vector3 as V;\n",
            "m/x.rs": "use super::V;\n",
        })
        self.assertEqual(self.edges(g), {("m/x.rs", "m/mod.rs"): {"V"}})

    def test_nested_use_groups(self):
        g = self.graph({
            "lib.rs": "pub mod m;\npub mod n;\npub mod user;\n",
            "m/mod.rs": "pub mod x;\npub mod y;\n",
            "m/x.rs": "pub struct X;\n",
            "m/y.rs": "pub struct Y;\npub fn f() {}\n",
            "n.rs": "pub struct N;\n",
            "user.rs": """\
                use crate::{
                    m::{x::X, y::{self, Y}},
                    n::N,
                };
                fn g() { y::f(); }
            """,
        })
        self.assertEqual(self.edges(g), {
            ("user.rs", "m/x.rs"): {"X"},
            ("user.rs", "m/y.rs"): {"Y", "f"},
            ("user.rs", "n.rs"): {"N"},
        })

    def test_inline_paths_super_and_module_alias(self):
        g = self.graph({
            "lib.rs": "pub mod algo;\npub mod task;\n",
            "algo/mod.rs": "mod fk;\npub use fk::forward;\n",
            "algo/fk.rs": "pub fn forward() {}\n",
            "task/mod.rs": "pub mod a;\npub mod b;\npub mod deep;\n",
            "task/a.rs": """\
                use crate::algo;
                pub struct Info { pub x: u8 }
                fn run() { algo::forward(); }
            """,
            "task/b.rs": "fn f() -> super::a::Info { super::a::Info { x: 1 } }\n",
            "task/deep/mod.rs": "pub mod c;\n",
            "task/deep/c.rs": "fn f(i: &super::super::a::Info) {}\n",
        })
        self.assertEqual(self.edges(g), {
            ("task/a.rs", "algo/fk.rs"): {"forward"},
            ("task/b.rs", "task/a.rs"): {"Info"},
            ("task/deep/c.rs", "task/a.rs"): {"Info"},
        })

    def test_inline_module_and_serde_path(self):
        g = self.graph({
            "lib.rs": "pub mod limits;\npub mod model;\n",
            "limits.rs": "pub mod exact {\n    pub fn exact() {}\n}\n",
            "model.rs": """\
                #[derive(Deserialize)]
                struct S {
                    #[serde(default, deserialize_with = "crate::limits::exact::exact")]
                    a: f64,
                }
            """,
        })
        self.assertEqual(self.edges(g), {("model.rs", "limits.rs"): {"exact::exact"}})

    def test_extern_crate_references_are_kept_apart(self):
        lib = ig.Crate(self.write("mylib", {
            "lib.rs": "pub mod model;\npub use model::Model;\n",
            "model/mod.rs": "mod data;\npub use data::Model;\n",
            "model/data.rs": "pub struct Model;\n",
        }), "mylib")
        g = self.graph({"main.rs": "mod cli;\nuse mylib::Model;\n", "cli.rs": "pub fn f() {}\n"},
                       name="app", externs={"mylib": lib})
        self.assertEqual(self.edges(g), {})
        self.assertEqual(set(g.ext), {("main.rs", "mylib", "model/data.rs")})


class Ignored(CrateTest):
    def test_cfg_test_module_is_ignored(self):
        g = self.graph({
            "lib.rs": "mod a;\nmod b;\nmod c;\n",
            "a.rs": """\
                pub fn real() {}

                #[cfg(test)]
                mod tests {
                    use crate::b::B;
                    #[test]
                    fn t() {
                        let s = "}";
                        let c = '}';
                        /* } */
                        let _ = crate::b::B;
                    }
                }

                fn after() { crate::c::h(); }
            """,
            "b.rs": "pub struct B;\n",
            "c.rs": "pub fn h() {}\n",
        })
        self.assertEqual(self.edges(g), {("a.rs", "c.rs"): {"h"}})
        info = g.crate.files["a.rs"]
        self.assertEqual(info.lines, 15)
        self.assertEqual(info.lines - info.test_lines, 4)

    def test_paths_in_comments_and_strings_are_ignored(self):
        g = self.graph({
            "lib.rs": "//! See crate::b::B.\nmod a;\nmod b;\n",
            "a.rs": """\
                // crate::b::B
                /// [`B`](crate::b::B)
                /* crate::b::B /* nested */ crate::b::B */
                fn f() {
                    let s = "crate::b::B";
                    let r = r#"crate::b::B "quoted" "#;
                    let q = '"';
                    let l: &'static str = "x";
                    let e = "\\"crate::b::B";
                }
            """,
            "b.rs": "pub struct B;\n",
        })
        self.assertEqual(self.edges(g), {})


class Floors(CrateTest):
    FILES = {
        "lib.rs": "pub mod base;\npub mod model;\npub mod algo;\n",
        "base.rs": "pub struct E;\n",
        "model.rs": "use crate::base::E;\nuse crate::algo::run;\npub struct M;\n",
        "algo.rs": "use crate::model::M;\npub fn run() {}\n",
    }

    def test_floor_violation_found(self):
        g = self.graph(self.FILES)
        bad = ig.violations(g, ig.parse_floors("base;model;algo"))
        self.assertEqual([(a, b, set(n)) for a, b, n in bad], [("model.rs", "algo.rs", {"run"})])
        self.assertEqual(ig.violations(g, ig.parse_floors("base;model,algo")), [])  # one floor: no order inside it

    def test_check_exit_status_and_summary(self):
        src = self.write("floors", self.FILES)
        out = io.StringIO()
        code = ig.main([src, "--floors", "base;model;algo", "--check"], out=out)
        self.assertEqual(code, 1)  # a cycle model <-> algo and a floor violation
        last = out.getvalue().strip().splitlines()[-1]
        self.assertEqual(last, "summary: 4 files, 3 edges, 1 cycle, 1 floor violation, 0 files over the 600-line limit")
        self.assertEqual(ig.main([src, "--floors", "", "--max-lines", "1"], out=io.StringIO()), 0)


if __name__ == "__main__":
    unittest.main()
