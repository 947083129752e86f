"""The TBox, ontologies/planning.ttl: well formed, documented, in step with
owl2pddl.vocab, OWL 2 DL, and a reasoner finds populated KBs consistent and
broken ones inconsistent."""
from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from rdflib import BNode, Graph, Literal, URIRef
from rdflib.compare import isomorphic

from owl2pddl import vocab as V
from owl2pddl.kb.populate import populate_domain, populate_problem
from owl2pddl.kb.tbox import load_tbox
from test_kb_roundtrip import BLOCKS, KITCHEN, KITCHEN_PROBLEM

OWL, RDF, RDFS = V.OWL, V.RDF, V.RDFS
ENTITY_KINDS = (OWL.Class, OWL.ObjectProperty, OWL.DatatypeProperty,
                OWL.AnnotationProperty, OWL.NamedIndividual)


@pytest.fixture(scope="module")
def tbox() -> Graph:
    return load_tbox()


def declared(graph: Graph) -> dict[URIRef, set]:
    """IRI -> the entity kinds it is declared with."""
    found: dict[URIRef, set] = {}
    for kind in ENTITY_KINDS:
        for term in graph.subjects(RDF.type, kind):
            if isinstance(term, URIRef):
                found.setdefault(term, set()).add(kind)
    return found


def vocabulary_terms() -> set[URIRef]:
    return {value for name, value in vars(V).items()
            if isinstance(value, URIRef) and not name.startswith("_")
            and (value.startswith(V.PLAN) or value.startswith(V.O2P))}


# ---------------------------------------------------------------------------
# Structure and documentation


def test_the_turtle_parses(tbox):
    assert (V.ONTOLOGY_IRI, RDF.type, OWL.Ontology) in tbox
    ttl = Path(__file__).resolve().parent.parent / "ontologies" / "planning.ttl"
    assert isomorphic(Graph().parse(ttl), tbox)  # the packaged copy is the file


def test_every_term_has_one_label_and_one_comment(tbox):
    for term in list(declared(tbox)) + [V.ONTOLOGY_IRI]:
        for prop in (RDFS.label, RDFS.comment):
            values = list(tbox.objects(term, prop))
            assert len(values) == 1 and isinstance(values[0], Literal) and str(values[0]).strip(), \
                f"{term} needs exactly one {prop}"


@pytest.mark.parametrize("name", [
    "PlanningDomain", "PlanningProblem", "DomainAction", "ActionParameter",
    "ActionPrecondition", "ActionEffect", "DomainPredicate", "DomainConstant",
    "DomainRequirement", "ProblemObject", "InitialState", "GoalState", "Plan", "Planner",
    "FormulaNode", "LogicalConnective", "And", "Or", "Not", "AtomicFormula", "AssignmentEffect",
])
def test_planonto_and_planowl_classes_exist(tbox, name):
    assert (V.PLAN[name], RDF.type, OWL.Class) in tbox


@pytest.mark.parametrize("name, kind", [
    *[(n, OWL.ObjectProperty) for n in (
        "hasAction", "hasPredicate", "hasParameter", "hasPrecondition", "hasEffect",
        "hasRequirement", "hasConstant", "hasProblem", "hasObject", "hasInitialState",
        "hasGoalState", "hasPlan", "hasHighRelevancePlanner", "hasMediumRelevancePlanner",
        "hasLowRelevancePlanner", "hasRootNode", "assignsFluent", "belongsToDomain")],
    ("assignsValue", OWL.DatatypeProperty), ("hasArgumentIndex", OWL.DatatypeProperty),
    ("hasSyntax", OWL.DatatypeProperty), ("hasDomainDescription", OWL.AnnotationProperty),
])
def test_planonto_and_planowl_properties_exist(tbox, name, kind):
    assert (V.PLAN[name], RDF.type, kind) in tbox


def test_vocab_and_ontology_list_the_same_terms(tbox):
    in_ttl = set(declared(tbox))
    in_vocab = vocabulary_terms()
    assert in_vocab - in_ttl == set(), "in vocab.py but not declared in planning.ttl"
    assert in_ttl - in_vocab == set(), "declared in planning.ttl but not in vocab.py"
    for table in (V.COMPARISON_CLASSES, V.ARITH_CLASSES, V.NUMERIC_EFFECT_CLASSES,
                  V.TIMED_CONDITION_CLASSES, V.TIMED_EFFECT_CLASSES, V.MODAL_CLASSES,
                  V.METRIC_CLASSES):
        assert set(table.values()) <= in_ttl


@pytest.mark.parametrize("prop", [
    V.hasArgumentIndex, V.hasPosition, V.assignsValue, V.belongsToDomain, V.belongsToProblem,
    V.lexicalForm, V.refersToTerm, V.refersToPredicate, V.assignsFluent, V.hasRootNode,
    V.hasBody, V.kbId,
])
def test_functional_properties(tbox, prop):
    assert (prop, RDF.type, OWL.FunctionalProperty) in tbox


def test_key_disjointness_and_cardinalities(tbox):
    members = [set(tbox.items(lst)) for lst in tbox.objects(None, OWL.members)]
    assert any({V.And, V.Or, V.Not} <= m for m in members)
    assert any({V.LogicalConnective, V.AtomicFormula} <= m for m in members)
    assert any({V.ParameterizedElement, V.FormulaNode, V.PlanningDomain} <= m for m in members)

    def cardinality(cls, prop):
        for restriction in tbox.objects(cls, RDFS.subClassOf):
            if (restriction, OWL.onProperty, prop) in tbox:
                value = tbox.value(restriction, OWL.cardinality)
                if value is not None:
                    return int(value)
        return None

    assert cardinality(V.Not, V.hasOperand) == 1
    assert cardinality(V.Imply, V.hasAntecedent) == 1
    assert cardinality(V.Imply, V.hasConsequent) == 1
    assert cardinality(V.Equality, V.hasArgument) == 2
    assert cardinality(V.HoldDuring, V.hasNumericBound) == 2


# ---------------------------------------------------------------------------
# OWL 2 DL, checked structurally


def test_no_iri_is_declared_as_two_kinds_of_entity(tbox):
    punned = {t: k for t, k in declared(tbox).items() if len(k) > 1}
    assert punned == {}


def test_every_iri_the_axioms_use_is_declared(tbox):
    known = set(declared(tbox)) | {V.ONTOLOGY_IRI}
    builtin = (str(OWL), str(RDF), str(RDFS), str(V.XSD))
    for s, p, o in tbox:
        for term in (s, p, o):
            if isinstance(term, URIRef) and not str(term).startswith(builtin):  # not URIRef's
                assert term in known or p == RDFS.seeAlso, term


def test_cardinalities_are_on_simple_object_properties_only(tbox):
    transitive = set(tbox.subjects(RDF.type, OWL.TransitiveProperty))
    assert transitive == set()  # nothing transitive, so every property is simple
    data = set(tbox.subjects(RDF.type, OWL.DatatypeProperty))
    for kind in (OWL.InverseFunctionalProperty, OWL.AsymmetricProperty,
                 OWL.IrreflexiveProperty, OWL.SymmetricProperty):
        assert not data & set(tbox.subjects(RDF.type, kind)), kind
    annotation = set(tbox.subjects(RDF.type, OWL.AnnotationProperty))
    used = set(tbox.objects(None, OWL.onProperty))
    assert not annotation & used


def test_populated_kbs_use_only_declared_terms(tbox):
    terms = set(declared(tbox)) | {V.ONTOLOGY_IRI}
    graph = populate_domain(KITCHEN, "k") + populate_problem(KITCHEN_PROBLEM, "k")
    for s, p, o in graph:
        assert p in terms or p in (RDF.type, RDFS.subClassOf, OWL.disjointWith), p
        if p == RDF.type and not str(o).startswith(V.KB_BASE):
            assert o in terms or o == OWL.Class, o
        assert not isinstance(s, BNode) and not isinstance(o, BNode)


# ---------------------------------------------------------------------------
# HermiT, through owlready2

needs_java = pytest.mark.skipif(shutil.which("java") is None,
                                reason="HermiT needs Java: no 'java' on PATH")


def consistent(graph: Graph, tmp_path: Path) -> tuple[bool, list]:
    """Whether HermiT finds ``graph`` consistent, and its unsatisfiable
    classes.  owlready2 does not read Turtle: it gets N-Triples."""
    owlready2 = pytest.importorskip("owlready2")
    path = tmp_path / "kb.nt"
    graph.serialize(str(path), format="nt", encoding="utf-8")
    world = owlready2.World()
    ontology = world.get_ontology(path.as_uri()).load()
    try:
        with ontology:
            owlready2.sync_reasoner(world, infer_property_values=False, debug=0)
    except owlready2.OwlReadyInconsistentOntologyError:
        return False, []
    return True, list(world.inconsistent_classes())


@needs_java
def test_hermit_finds_the_tbox_and_a_populated_kb_consistent(tbox, tmp_path):
    graph = tbox + populate_domain(KITCHEN, "k") + populate_problem(KITCHEN_PROBLEM, "k")
    assert consistent(graph, tmp_path) == (True, [])


@needs_java
def test_hermit_finds_a_populated_corpus_domain_consistent(tbox, tmp_path, corpus):
    parser = pytest.importorskip("owl2pddl.pddl.parser", reason="PDDL front end not built yet")
    pairs = {name: (d, ps) for name, d, ps in corpus}
    if "zenotravel-strips-automatic-2002" not in pairs:
        pytest.skip("zenotravel is not in the corpus")
    domain_file, (problem_file, *_) = pairs["zenotravel-strips-automatic-2002"]
    domain = parser.parse_domain(domain_file.read_text(), str(domain_file))
    problem = parser.parse_problem(problem_file.read_text(), str(problem_file), domain)
    graph = tbox + populate_domain(domain, "zeno") + populate_problem(problem, "zeno")
    assert consistent(graph, tmp_path) == (True, [])


def _blocks(tbox) -> Graph:
    return tbox + populate_domain(BLOCKS, "bw")


def _iri(path: str) -> URIRef:
    return URIRef(V.KB_BASE + path)


@needs_java
def test_hermit_refuses_a_node_both_and_and_or(tbox, tmp_path):
    graph = _blocks(tbox)
    graph.add((_iri("bw/action/stack/pre"), RDF.type, V.Or))
    assert consistent(graph, tmp_path)[0] is False


@needs_java
def test_hermit_refuses_a_not_with_two_operands(tbox, tmp_path):
    """OWL makes no unique-name assumption: the two operands are told apart
    by their (functional) positions, as populated nodes always are."""
    graph = _blocks(tbox)
    node = _iri("bw/bad/not")
    graph.add((node, RDF.type, V.Not))
    for k in (0, 1):
        child = _iri(f"bw/bad/not/{k}")
        graph.add((node, V.hasOperand, child))
        graph.add((child, RDF.type, V.AtomicFormula))
        graph.add((child, V.hasPosition, Literal(k)))
    assert consistent(graph, tmp_path)[0] is False


@needs_java
def test_hermit_refuses_an_add_effect_assigning_false(tbox, tmp_path):
    graph = _blocks(tbox)
    graph.set((_iri("bw/action/stack/eff/1"), V.assignsValue, Literal(False)))
    assert consistent(graph, tmp_path)[0] is False


@needs_java
def test_hermit_refuses_an_object_of_two_sibling_types(tbox, tmp_path):
    from owl2pddl.ir import Domain, Problem, TypeDecl, TypedName
    domain = Domain("d", types=(TypeDecl("truck"), TypeDecl("city")))
    problem = Problem("p", "d", objects=(TypedName("a", "truck"),))
    graph = tbox + populate_domain(domain, "d") + populate_problem(problem, "d")
    assert consistent(graph, tmp_path) == (True, [])
    graph.add((_iri("d/problem/p/object/a"), RDF.type, _iri("d/type/city")))
    assert consistent(graph, tmp_path)[0] is False
