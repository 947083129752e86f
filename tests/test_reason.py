"""HermiT over knowledge bases: consistency, localised findings, the
verdict cache, and inferred object types for extraction.

Tests that run HermiT need Java and owlready2 and are skipped without
them; the module cutting, the explanations and the cache are tested
without a reasoner too."""
from __future__ import annotations

import importlib.util
import json
import shutil
from dataclasses import replace

import pytest
from rdflib import BNode, Graph, Literal, URIRef

from owl2pddl import ir
from owl2pddl import vocab as V
from owl2pddl.check import reason_hermit
from owl2pddl.check.cache import Cache, ModuleVerdict, content_key
from owl2pddl.check.reason import ReasonOptions, inferred_object_types, reason
from owl2pddl.check.reason_explain import Axioms, explain
from owl2pddl.check.reason_modules import kb_id_of, partition, split_modules
from owl2pddl.check.report import Finding
from owl2pddl.errors import KBError
from owl2pddl.kb.extract import extract_problem
from owl2pddl.kb.iri import curie
from owl2pddl.kb.store import import_into, new_kb
from owl2pddl.kb.tbox import load_tbox
from test_kb_roundtrip import BLOCKS, KITCHEN, KITCHEN_PROBLEM

RDF, RDFS, OWL = V.RDF, V.RDFS, V.OWL
EX = "http://example.org/orchard#"


def _hermit_missing() -> str:
    if shutil.which("java") is None:
        return "HermiT needs Java: no 'java' on PATH"
    if importlib.util.find_spec("owlready2") is None:
        return "HermiT runs through owlready2, which is not installed"
    return ""


needs_hermit = pytest.mark.skipif(bool(_hermit_missing()), reason=_hermit_missing() or "-")


def kb(path: str) -> URIRef:
    return URIRef(V.KB_BASE + path)


@pytest.fixture(scope="module")
def tbox() -> Graph:
    return load_tbox()


TYPED = ir.Domain(
    "d", requirements=(":typing",),
    types=(ir.TypeDecl("truck"), ir.TypeDecl("city")),
    predicates=(ir.PredicateDecl("at", (ir.TypedName("?t", "truck"), ir.TypedName("?c", "city"))),),
    structures=(ir.Action("drive", (ir.TypedName("?t", "truck"), ir.TypedName("?c", "city")),
                          ir.Atom("at", (ir.Var("?t"), ir.Var("?c"))),
                          ir.AddEffect(ir.Atom("at", (ir.Var("?t"), ir.Var("?c"))))),))
TYPED_PROBLEM = ir.Problem("p", "d", objects=(ir.TypedName("a", "truck"), ir.TypedName("b", "city")),
                           goal=ir.Atom("at", (ir.Const("a"), ir.Const("b"))))


def blocks() -> Graph:
    return import_into(new_kb(), "bw", BLOCKS)


def typed() -> Graph:
    return import_into(new_kb(), "d", TYPED, (TYPED_PROBLEM,))


def two_domain_base() -> Graph:
    return import_into(blocks(), "k", KITCHEN, (KITCHEN_PROBLEM,))


# ---------------------------------------------------------------------------
# Broken KBs, each breaking a different kind of axiom of planning.ttl


def and_and_or(g):
    g.add((kb("bw/action/stack/pre"), RDF.type, V.Or))


def not_with_two_operands(g):
    n = kb("bw/bad/not")
    g.add((n, RDF.type, V.Not))
    for k in (0, 1):
        g.add((n, V.hasOperand, kb(f"bw/bad/not/{k}")))
        g.add((kb(f"bw/bad/not/{k}"), RDF.type, V.AtomicFormula))
        g.add((kb(f"bw/bad/not/{k}"), V.hasPosition, Literal(k)))


def two_sibling_types(g):
    g.add((kb("d/problem/p/object/a"), RDF.type, kb("d/type/city")))


def two_argument_indexes(g):
    g.add((kb("bw/action/stack/pre/0/arg/0"), V.hasArgumentIndex, Literal(1)))


def two_domains(g):
    g.add((kb("bw/action/stack/pre/0"), V.belongsToDomain, kb("k/domain")))


def add_effect_false(g):
    g.set((kb("bw/action/stack/eff/1"), V.assignsValue, Literal(False)))


def action_and_predicate(g):
    g.add((kb("bw/action/stack"), RDF.type, V.DomainPredicate))


def two_parents(g):
    g.add((kb("bw/bad/or"), RDF.type, V.Or))
    g.add((kb("bw/bad/or"), V.hasOperand, kb("bw/action/stack/pre/0")))


def own_child(g):
    g.add((kb("bw/bad/loop"), RDF.type, V.And))
    g.add((kb("bw/bad/loop"), V.hasOperand, kb("bw/bad/loop")))


def negative_position(g):
    g.set((kb("bw/action/stack"), V.hasPosition, Literal(-1)))


def imply_with_operand(g):
    g.add((kb("bw/bad/imply"), RDF.type, V.Imply))
    g.add((kb("bw/bad/imply"), V.hasOperand, kb("bw/bad/imply/0")))


def condition_in_effect(g):
    g.add((kb("bw/action/stack/eff"), V.hasOperand, kb("bw/bad/atom")))
    g.add((kb("bw/bad/atom"), RDF.type, V.AtomicFormula))
    g.add((kb("bw/bad/atom"), V.hasPosition, Literal(2)))


def predicate_with_precondition(g):
    g.add((kb("bw/predicate/on"), V.hasPrecondition, kb("bw/bad/precondition")))
    g.add((kb("bw/bad/precondition"), RDF.type, V.ActionPrecondition))


def parameter_of_a_type(g):
    g.add((kb("d/action/drive/param/t"), RDF.type, kb("d/type/truck")))


BROKEN = [  # (builder, base KB, focus, words the message must hold)
    (and_and_or, blocks, "bw:action/stack/pre", ["both a plan:And and a plan:Or", "disjoint"]),
    (not_with_two_operands, blocks, "bw:bad/not",
     ["is a plan:Not", "exactly 1 o2p:hasOperand", "bw:bad/not/0 and bw:bad/not/1"]),
    (two_sibling_types, typed, "d:problem/p/object/a",
     ["both a d:type/city and a d:type/truck", "the KB declares disjoint"]),
    (two_argument_indexes, blocks, "bw:action/stack/pre/0/arg/0",
     ["2 values for plan:hasArgumentIndex", "functional"]),
    (two_domains, two_domain_base, "bw:action/stack/pre/0",
     ["2 values for plan:belongsToDomain", "bw:domain and k:domain"]),
    (add_effect_false, blocks, "bw:action/stack/eff/1",
     ["is a o2p:AddEffect", "plan:assignsValue must be true, but it is false"]),
    (action_and_predicate, blocks, "bw:action/stack", ["plan:DomainAction", "plan:DomainPredicate"]),
    (two_parents, blocks, "bw:action/stack/pre/0",
     ["bw:action/stack/pre (by o2p:hasOperand)", "bw:bad/or (by o2p:hasOperand)",
      "o2p:hasChild is inverse functional", "plan:And", "plan:Or"]),
    (own_child, blocks, "bw:bad/loop", ["its own o2p:hasOperand", "irreflexive"]),
    (negative_position, blocks, "bw:action/stack",
     ["o2p:hasPosition of bw:action/stack is -1", "not a xsd:nonNegativeInteger"]),
    (imply_with_operand, blocks, "bw:bad/imply", ["is a o2p:Imply", "no o2p:hasOperand", "has 1"]),
    (condition_in_effect, blocks, "bw:bad/atom",
     ["a o2p:Condition (as a plan:AtomicFormula)",
      "a o2p:Effect (as the o2p:hasOperand of bw:action/stack/eff, a o2p:ConjunctiveEffect)"]),
    (predicate_with_precondition, blocks, "bw:predicate/on",
     ["plan:DomainAction (as the subject of plan:hasPrecondition)", "plan:DomainPredicate"]),
    (parameter_of_a_type, typed, "d:action/drive/param/t",
     ["o2p:PDDLObject (as a d:type/truck)", "o2p:Variable (as a plan:ActionParameter)"]),
]


@needs_hermit
@pytest.mark.parametrize("base", [blocks, typed, two_domain_base])
def test_the_kbs_to_break_are_sound(base):
    result = reason(base())
    assert result.report.findings == () and result.consistent


def broken_verdicts(tmp_path_factory) -> Cache:
    """One cache of the broken KBs' verdicts for the session: ``test_lint``
    lints the same KBs through the command line, and whichever of the two
    runs first localises each inconsistency with HermiT."""
    return Cache(tmp_path_factory.getbasetemp() / "broken-kb-verdicts")


@needs_hermit
@pytest.mark.parametrize("breaker, base, focus, words", BROKEN, ids=[b[0].__name__ for b in BROKEN])
def test_each_broken_kb_gives_its_own_finding(breaker, base, focus, words, tmp_path_factory):
    graph = base()
    breaker(graph)
    result = reason(graph, kb_file="kb.ttl", cache=broken_verdicts(tmp_path_factory))
    (finding,) = result.report.findings
    assert (finding.check, finding.code, finding.file) == ("reason", "inconsistent", "kb.ttl")
    assert finding.focus == focus
    for word in words:
        assert word in finding.message, finding.message
    assert not result.report.ok and not result.consistent
    assert "search stopped" not in finding.message  # minimal, well within the budget
    assert result.timing.hermit_calls <= 1 + ReasonOptions().max_calls


@needs_hermit
def test_a_type_below_two_disjoint_siblings_is_an_unsatisfiable_class():
    graph = typed()
    hybrid = kb("d/type/hybrid")
    graph.add((hybrid, RDF.type, OWL.Class))
    graph.add((hybrid, RDFS.subClassOf, kb("d/type/truck")))
    graph.add((hybrid, RDFS.subClassOf, kb("d/type/city")))
    result = reason(graph)
    (finding,) = result.report.findings
    assert (finding.code, finding.focus, finding.domain) == ("unsatisfiable-class", "d:type/hybrid", "d")
    assert "subclass of both d:type/city and d:type/truck" in finding.message
    assert finding.related == ("d:type/city", "d:type/truck")
    assert result.consistent  # no instance, so no contradiction


@needs_hermit
def test_an_instance_of_an_unsatisfiable_type_is_blamed_with_the_reason():
    graph = typed()
    hybrid = kb("d/type/hybrid")
    graph.add((hybrid, RDFS.subClassOf, kb("d/type/truck")))
    graph.add((hybrid, RDFS.subClassOf, kb("d/type/city")))
    graph.add((kb("d/problem/p/object/b"), RDF.type, hybrid))
    (finding,) = reason(graph).report.findings
    assert (finding.code, finding.focus) == ("inconsistent", "d:problem/p/object/b")
    assert "(as a d:type/hybrid)" in finding.message


@needs_hermit
def test_class_axioms_that_contradict_on_their_own_are_blamed_not_an_individual():
    graph = blocks()
    graph.add((OWL.Thing, RDFS.subClassOf, OWL.Nothing))  # no model at all, individuals or not
    (finding,) = reason(graph).report.findings
    assert (finding.code, finding.focus) == ("inconsistent", "owl:Thing")
    assert finding.message == ("the class and property axioms of bw contradict the ontology "
                               "by themselves (those about owl:Thing)")


@needs_hermit
def test_a_tight_budget_says_the_search_was_cut_short():
    graph = blocks()
    two_parents(graph)
    (finding,) = reason(graph, options=ReasonOptions(max_calls=1)).report.findings
    assert finding.code == "inconsistent"
    assert "the search stopped after 1 reasoner calls" in finding.message


@needs_hermit
def test_hermit_leaves_no_temporary_file(tmp_path, monkeypatch):
    import tempfile
    scratch = tmp_path / "tmp"
    scratch.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(scratch))
    graph = blocks()
    and_and_or(graph)  # owlready2 keeps HermiT's input file when HermiT fails
    assert reason(graph).report.findings
    assert list(scratch.iterdir()) == [] and tempfile.tempdir == str(scratch)


def test_no_java_is_a_reasoner_error(monkeypatch):
    owlready2 = pytest.importorskip("owlready2")
    monkeypatch.setattr(owlready2, "JAVA_EXE", "/nonexistent/java")
    with pytest.raises(reason_hermit.ReasonerError, match="HermiT needs Java"):
        reason(blocks())


# ---------------------------------------------------------------------------
# The corpus, localisation in a larger KB, the cache


def corpus_kb(corpus, names=None) -> Graph:
    from owl2pddl.driver import read_pddl
    graph = new_kb()
    for name, domain_file, problem_files in corpus:
        if names is None or name in names:
            domain, problems = read_pddl(str(domain_file), [str(p) for p in problem_files])
            graph = import_into(graph, name, domain, problems)
    return graph


FIVE = ("blocks-strips-untyped-2000", "child-snack-sequential-optimal-2014",
        "elevator-adl-simple-typed-2000", "hiking-sequential-optimal-2014",
        "zenotravel-strips-automatic-2002")


@needs_hermit
@pytest.mark.slow
def test_the_whole_corpus_is_consistent_with_no_unsatisfiable_class(corpus, tmp_path):
    graph = corpus_kb(corpus)
    result = reason(graph, cache=Cache(tmp_path))
    assert result.report.findings == ()
    assert result.timing.modules == len(corpus) and result.timing.cached == 0
    objects = {i for i in result.inferred_types if "/problem/" in i}
    assert objects and all(str(V.ProblemObject) in result.inferred_types[i] for i in objects)
    again = reason(graph, cache=Cache(tmp_path))
    assert (again.timing.cached, again.timing.hermit_calls) == (len(corpus), 0)
    assert again.inferred_types == result.inferred_types


@needs_hermit
def test_localisation_in_five_domains_blames_the_broken_node_only(corpus, tmp_path):
    graph = corpus_kb(corpus, FIVE)
    assert len(split_modules(graph, load_tbox())) == 5
    hiking = "hiking-sequential-optimal-2014"
    broken = min(s for s in graph.subjects(RDF.type, V.And) if kb_id_of(s) == hiking)
    graph.add((broken, RDF.type, V.Not))
    result = reason(graph, cache=Cache(tmp_path))
    (finding,) = result.report.findings
    assert finding.focus == curie(str(broken))
    assert finding.domain == hiking
    assert "both a plan:And and a plan:Not" in finding.message
    assert not any(r.startswith(other) for r in finding.related for other in FIVE if other != hiking)
    assert result.timing.cached == 0 and result.timing.modules == 5
    assert len(list(tmp_path.glob("*.json"))) == 5  # the clean four are cached too


@needs_hermit
def test_a_second_reason_over_the_same_kb_starts_no_jvm(tmp_path, monkeypatch):
    graph = import_into(typed(), "bw", BLOCKS)
    and_and_or(graph)
    first = reason(graph, cache=Cache(tmp_path), kb_file="a.ttl")
    assert first.timing.hermit_calls >= 2 and len(list(tmp_path.glob("*.json"))) == 2

    def no_jvm(*args, **kwargs):
        raise AssertionError("HermiT was started")

    monkeypatch.setattr(reason_hermit, "run_hermit", no_jvm)
    monkeypatch.setattr("owlready2.sync_reasoner_hermit", no_jvm)
    second = reason(graph, cache=Cache(tmp_path), kb_file="b.ttl")
    assert (second.timing.hermit_calls, second.timing.cached) == (0, 2)
    assert second.inferred_types == first.inferred_types
    assert [f.file for f in second.report.findings] == ["b.ttl"]
    assert list(map(without_file, second.report.findings)) == list(map(without_file, first.report.findings))


def without_file(finding: Finding) -> Finding:
    return replace(finding, file="")


@needs_hermit
def test_adding_a_domain_reasons_over_the_new_one_only(tmp_path, monkeypatch):
    graph = typed()
    reason(graph, cache=Cache(tmp_path))
    runs = []
    real = reason_hermit.run_hermit
    monkeypatch.setattr(reason_hermit, "run_hermit", lambda docs, **kw: runs.append(1) or real(docs, **kw))
    result = reason(import_into(graph, "bw", BLOCKS), cache=Cache(tmp_path))
    assert (len(runs), result.timing.cached, result.timing.modules) == (1, 1, 2)


@needs_hermit
def test_a_corrupted_cache_file_is_ignored_and_rewritten(tmp_path):
    graph = typed()
    first = reason(graph, cache=Cache(tmp_path))
    (path,) = tmp_path.glob("*.json")
    for junk in (b"", b"{not json", b'{"version": 1}', json.dumps({"version": 1, "key": path.stem}).encode(),
                 b"\xff\xfe", b"[]"):
        path.write_bytes(junk)
        again = reason(graph, cache=Cache(tmp_path))
        assert again.timing.cached == 0 and again.inferred_types == first.inferred_types
        assert ModuleVerdict.from_json(path.read_bytes(), path.stem).consistent


# ---------------------------------------------------------------------------
# Inferred object types, end to end


def orchard(problem_file="p01.pddl") -> tuple[Graph, str]:
    """object-arrangement with apple1 typed ex:GrannySmith only, where
    ex:GrannySmith is a subclass of the domain's apple class."""
    from owl2pddl.driver import read_pddl
    from owl2pddl.ontologies import __file__ as here
    from pathlib import Path
    folder = Path(here).parent / "domains" / "object-arrangement"
    domain, problems = read_pddl(str(folder / "domain.pddl"), [str(folder / problem_file)])
    graph = import_into(new_kb(), "oa", domain, problems)
    granny = URIRef(EX + "GrannySmith")
    graph.add((granny, RDF.type, OWL.Class))
    graph.add((granny, RDFS.subClassOf, kb("oa/type/apple")))
    apple = kb(f"oa/problem/{problems[0].name}/object/apple1")
    graph.remove((apple, RDF.type, None))
    graph.remove((apple, V.declaredType, None))
    graph.add((apple, RDF.type, granny))
    return graph, problems[0].name


@needs_hermit
def test_an_object_typed_by_a_subclass_extracts_with_the_domain_type():
    from owl2pddl.pddl.writer import write_problem
    graph, name = orchard()
    with pytest.raises(KBError, match="should be a plan:ProblemObject"):
        extract_problem(graph, "oa", name)  # without reasoning: untyped, refused as today
    result = reason(graph)
    assert result.report.findings == ()
    inferred = result.inferred_types[str(kb(f"oa/problem/{name}/object/apple1"))]
    assert {EX + "GrannySmith", str(kb("oa/type/fruit")), str(kb("oa/type/food"))} <= inferred
    types = inferred_object_types(result, graph, "oa", name)
    assert types == {"apple1": "apple"}  # the declared objects keep their own
    problem = extract_problem(graph, "oa", name, object_types=types)
    assert "    apple1 - apple\n" in write_problem(problem)
    assert ir.TypedName("banana1", "banana") in problem.objects


@needs_hermit
def test_an_object_of_two_disjoint_types_is_inconsistent_not_typed():
    graph, name = orchard()
    graph.add((URIRef(EX + "GrannySmith"), RDFS.subClassOf, kb("oa/type/bowl")))  # an item and a container
    result = reason(graph)
    (finding,) = result.report.findings
    assert finding.focus == f"oa:problem/{name}/object/apple1" and "oa:type/container" in finding.message
    assert inferred_object_types(result, graph, "oa", name) == {}  # nothing is known of it


@needs_hermit
def test_an_object_between_two_incomparable_types_is_a_kb_error():
    """Members of an (either ...) are not declared disjoint, so an object
    may be inferred to be of both."""
    domain = ir.Domain("e", requirements=(":typing",), types=(
        ir.TypeDecl("a"), ir.TypeDecl("b"), ir.TypeDecl("c", ir.Either(("a", "b")))))
    graph = import_into(new_kb(), "e", domain, (ir.Problem("q", "e", objects=(ir.TypedName("x", "c"),)),))
    both, x = URIRef(EX + "AB"), kb("e/problem/q/object/x")
    graph.add((both, RDFS.subClassOf, kb("e/type/a")))
    graph.add((both, RDFS.subClassOf, kb("e/type/b")))
    graph.remove((x, RDF.type, None))
    graph.remove((x, V.declaredType, None))
    graph.add((x, RDF.type, both))
    result = reason(graph)
    assert result.report.findings == ()
    pattern = r"object 'x' \(e:problem/q/object/x\) .* incomparable types 'a' and 'b'"
    with pytest.raises(KBError, match=pattern):
        inferred_object_types(result, graph, "e", "q")


def test_declared_types_win_and_without_inferences_nothing_changes():
    graph = typed()
    plain = extract_problem(graph, "d", "p")
    assert extract_problem(graph, "d", "p", object_types={"a": "city"}) == plain
    assert extract_problem(graph, "d", "p", object_types={}) == plain


def test_an_inferred_type_must_be_a_type_of_the_domain():
    graph = typed()
    a = kb("d/problem/p/object/a")
    graph.remove((a, V.declaredType, None))
    with pytest.raises(KBError, match="inferred type 'boat' is not a type of this domain"):
        extract_problem(graph, "d", "p", object_types={"a": "boat"})
    assert ir.TypedName("a", "city") in extract_problem(graph, "d", "p", object_types={"a": "city"}).objects


# ---------------------------------------------------------------------------
# Without a reasoner: modules, partitions, explanations, the cache


def test_modules_are_domains_with_their_problems_and_foreign_terms(tbox):
    graph = import_into(typed(), "bw", BLOCKS)
    granny = URIRef(EX + "GrannySmith")
    graph.add((granny, RDF.type, OWL.Class))
    graph.add((granny, RDFS.subClassOf, kb("d/type/truck")))
    graph.add((V.And, RDFS.comment, Literal("shared by every module")))
    modules = split_modules(graph + tbox, tbox)  # the TBox, if merged in, is dropped
    assert [m.domains for m in modules] == [("bw",), ("d",)]
    bw, d = (set(m.triples) for m in modules)
    assert (granny, RDF.type, OWL.Class) in d and (granny, RDF.type, OWL.Class) not in bw
    assert all((V.And, RDFS.comment, Literal("shared by every module")) in m for m in (bw, d))
    assert sum(len(m.triples) for m in modules) == len(graph) + 1
    graph.add((kb("bw/action/stack"), V.belongsToDomain, kb("d/domain")))
    assert [m.label for m in split_modules(graph, tbox)] == ["bw+d"]


def test_a_partition_keeps_class_axioms_apart_from_individuals():
    part = partition(typed())
    assert str(kb("d/type/truck")) not in part.groups
    assert any(t[0] == kb("d/type/truck") for t in part.schema)
    assert str(kb("d/problem/p/object/a")) in part.groups
    assert str(kb("d/domain")) in part.groups


def test_explanations_need_no_reasoner(tbox):
    graph = blocks()
    and_and_or(graph)
    triples = [t for t in graph if t[0] == kb("bw/action/stack/pre")]
    reason_ = explain([kb("bw/action/stack/pre")], triples, Axioms(tbox))
    assert reason_.message == ("bw:action/stack/pre is both a plan:And and a plan:Or, "
                               "which the ontology declares disjoint")


def test_verdicts_survive_json_and_keys_follow_content(tmp_path):
    finding = Finding("", "reason", "inconsistent", "m", "bw:x", (), ("plan:And",), domain="bw")
    verdict = ModuleVerdict(False, ("urn:c",), {"urn:i": frozenset({"urn:c", "urn:d"})}, (finding,), 3, 1.5)
    key = content_key(b"tbox", b"module")
    assert key != content_key(b"tboxm", b"odule") != content_key(b"tbox", b"module2")
    cache = Cache(tmp_path / "deep" / "dir")
    assert cache.get(key) is None
    cache.put(key, verdict)
    assert cache.get(key) == verdict
    other = content_key(b"x")
    cache.path(key).rename(cache.path(other))
    assert cache.get(other) is None  # a file under the wrong key is not trusted


def test_the_cache_directory_follows_the_environment(tmp_path):
    assert Cache.default({"OWL2PDDL_CACHE_DIR": str(tmp_path)}).directory == tmp_path
    assert Cache.default({"XDG_CACHE_HOME": str(tmp_path)}).directory == tmp_path / "owl2pddl" / "reason"
    home = Cache.default({"XDG_CACHE_HOME": "relative"}).directory
    assert home.parts[-3:] == (".cache", "owl2pddl", "reason")


def test_an_unwritable_cache_is_skipped(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    Cache(blocker / "sub").put(content_key(b"x"), ModuleVerdict(True))  # no exception


def test_module_ntriples_are_the_canonical_sorted_ntriples(corpus, tbox):
    from owl2pddl.check.reason import module_ntriples
    from owl2pddl.kb.turtle import sorted_ntriples
    graph = corpus_kb(corpus, FIVE[:2])
    graph.add((kb("bw/odd"), V.pddlName, Literal('quote " backslash \\ newline \n é')))
    graph.add((kb("bw/odd"), RDFS.seeAlso, BNode()))  # relabelled canonically: the slow path
    for module in split_modules(graph, tbox):
        assert module_ntriples(module) == sorted_ntriples(module.graph()), module.label


def test_a_long_foreign_list_is_one_group_and_no_deep_recursion(tbox):
    from rdflib.collection import Collection
    graph = blocks()
    head, disjoint = BNode(), kb("bw/all-different")
    Collection(graph, head, [URIRef(f"{EX}c{i}") for i in range(3000)])
    graph.add((disjoint, RDF.type, OWL.AllDisjointClasses))
    graph.add((disjoint, OWL.members, head))
    (module,) = split_modules(graph, tbox)
    part = partition(module.triples)
    assert len([t for t in part.schema if isinstance(t[0], BNode)]) == 6000
    assert str(disjoint) not in part.groups and str(kb("bw/domain")) in part.groups


def test_hermit_jvm_options_are_passed_and_put_back(monkeypatch):
    """owlready2 starts `java` itself: our JVM options reach it through
    JDK_JAVA_OPTIONS for the call only, a user's own options kept after
    ours (so they win), and OWL2PDDL_JAVA_OPTIONS="" leaves the JVM alone."""
    import os

    from owl2pddl.check.reason_hermit import JAVA_OPTIONS, _jvm_options

    monkeypatch.delenv("JDK_JAVA_OPTIONS", raising=False)
    monkeypatch.delenv("OWL2PDDL_JAVA_OPTIONS", raising=False)
    with _jvm_options():
        assert os.environ["JDK_JAVA_OPTIONS"] == JAVA_OPTIONS
    assert "JDK_JAVA_OPTIONS" not in os.environ
    monkeypatch.setenv("JDK_JAVA_OPTIONS", "-Xmx1g")
    with _jvm_options():
        assert os.environ["JDK_JAVA_OPTIONS"] == f"{JAVA_OPTIONS} -Xmx1g"
    assert os.environ["JDK_JAVA_OPTIONS"] == "-Xmx1g"
    monkeypatch.delenv("JDK_JAVA_OPTIONS")
    monkeypatch.setenv("OWL2PDDL_JAVA_OPTIONS", "")
    with _jvm_options():
        assert "JDK_JAVA_OPTIONS" not in os.environ
