"""The type stub beamlqr.pyi beside the module names exactly the module's public API, and every
public function and class carries a docstring."""
import ast
import inspect
import pathlib
import unittest

import beamlqr


def stub_names(path):
    tree = ast.parse(path.read_text(encoding="utf-8"))
    names = set()
    for node in tree.body:
        if isinstance(node, (ast.FunctionDef, ast.ClassDef)):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
    return names


def stub_literals(path):
    """{alias: [names]} of every top-level `Alias = Literal["a", "b"]` of the stub."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    literals = {}
    for node in tree.body:
        if (isinstance(node, ast.Assign) and len(node.targets) == 1
                and isinstance(node.targets[0], ast.Name)
                and isinstance(node.value, ast.Subscript)
                and isinstance(node.value.value, ast.Name) and node.value.value.id == "Literal"):
            entries = node.value.slice
            elements = entries.elts if isinstance(entries, ast.Tuple) else [entries]
            literals[node.targets[0].id] = [element.value for element in elements]
    return literals


class StubTest(unittest.TestCase):
    def setUp(self):
        self.stub = pathlib.Path(beamlqr.__file__).with_name("beamlqr.pyi")

    def test_stub_sits_beside_the_module(self):
        self.assertTrue(self.stub.is_file(), self.stub)

    def test_stub_and_module_name_the_same_api(self):
        public = {name for name in dir(beamlqr) if not name.startswith("_")}
        stubbed = stub_names(self.stub) | {"__version__"}
        self.assertEqual(public - stubbed, set(), "in the module, missing from the stub")
        self.assertEqual(stubbed - public - {"__version__"}, set(),
                         "in the stub, missing from the module")

    def test_literal_names_are_the_library_name_tables(self):
        # Each `XName = Literal[...]` alias of the stub lists exactly the library's names, in
        # the order of its enumerators; every table the module binds has its alias.
        tables = beamlqr.name_tables()
        literals = stub_literals(self.stub)
        self.assertEqual(set(tables) - set(literals), set(), "tables without a stub alias")
        for alias, names in tables.items():
            with self.subTest(alias=alias):
                self.assertEqual(literals[alias], names)
        self.assertEqual(tables["ModeNormalizationName"], ["mass", "unit-max", "paper"])

    def test_every_public_name_is_documented(self):
        for name in dir(beamlqr):
            if name.startswith("_"):
                continue
            member = getattr(beamlqr, name)
            if inspect.isclass(member) or callable(member):
                with self.subTest(name=name):
                    self.assertTrue((member.__doc__ or "").strip(), name)


if __name__ == "__main__":
    unittest.main()
