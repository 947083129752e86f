"""The PDDL front end and writer: small named examples, the corpus round
trip, and every bad-input message pinned."""
from __future__ import annotations

import pytest

from owl2pddl import ir
from owl2pddl.diff import first_difference
from owl2pddl.errors import PddlError
from owl2pddl.pddl.parser import parse_domain, parse_problem
from owl2pddl.pddl.writer import write_domain, write_problem

from conftest import corpus_pairs

BW = """(define (domain bw)
  (:requirements :strips :typing)
  (:types block)
  (:predicates (on ?x ?y - block) (clear ?x - block))
  (:action stack :parameters (?x ?y - block)
    :precondition (and (clear ?y) BODY)
    :effect (and (on ?x ?y) (not (clear ?y)))))
"""


def bw(body: str = "(clear ?x)") -> str:
    return BW.replace("BODY", body)


# --- small named examples -------------------------------------------------


def test_blocks_example_reads_into_the_expected_ir():
    d = parse_domain(bw())
    assert d.name == "bw"
    assert d.requirements == (":strips", ":typing")
    assert d.types == (ir.TypeDecl("block"),)
    stack = d.actions[0]
    assert stack.parameters == (ir.TypedName("?x", "block"), ir.TypedName("?y", "block"))
    assert stack.precondition == ir.And((ir.Atom("clear", (ir.Var("?y"),)),
                                         ir.Atom("clear", (ir.Var("?x"),))))
    assert stack.effect == ir.AndEffect((
        ir.AddEffect(ir.Atom("on", (ir.Var("?x"), ir.Var("?y")))),
        ir.DelEffect(ir.Atom("clear", (ir.Var("?y"),)))))


def test_names_compare_case_insensitively_and_keep_the_declared_spelling():
    text = """(define (domain D) (:types Block) (:predicates (On ?x - Block))
      (:action Put :parameters (?B - BLOCK) :precondition (ON ?b) :effect (not (on ?B))))"""
    d = parse_domain(text)
    put = d.actions[0]
    assert put.parameters == (ir.TypedName("?B", "Block"),)
    assert put.precondition == ir.Atom("On", (ir.Var("?B"),))
    assert "(On ?B)" in write_domain(d) and "(:action Put" in write_domain(d)


def test_sections_may_come_in_any_order():
    text = """(define (domain d) (:predicates (p ?x - t)) (:types t)
      (:action a :effect (p c) :parameters ()) (:constants c - t))"""
    d = parse_domain(text)
    assert d.constants == (ir.TypedName("c", "t"),)
    assert write_domain(parse_domain(write_domain(d))) == write_domain(d)


def test_numbers_keep_their_lexical_form():
    d = parse_domain("""(define (domain n) (:functions (f) - number (g))
      (:action a :effect (and (increase (f) 5.0) (assign (g) -0.25))))""")
    effects = d.actions[0].effect.args
    assert [e.value for e in effects] == [ir.NumberLit("5.0"), ir.NumberLit("-0.25")]
    assert d.functions[0].type == "number" and d.functions[1].type is None
    assert "(increase (f) 5.0)" in write_domain(d)


def test_timed_initial_literals_and_a_predicate_named_at_are_told_apart():
    d = parse_domain("""(define (domain t) (:types loc) (:predicates (at ?l - loc) (open))
      (:durative-action go :parameters (?l - loc) :duration (= ?duration 2)
        :condition (at start (at ?l)) :effect (at end (not (at ?l)))))""")
    go = d.actions[0]
    assert go.condition == ir.Timed("start", ir.Atom("at", (ir.Var("?l"),)))
    p = parse_problem("""(define (problem p) (:domain t) (:objects l1 - loc)
      (:init (at l1) (at 10 (open)) (at 20 (not (at l1)))) (:goal (open)))""", domain=d)
    assert p.init == (ir.Atom("at", (ir.Const("l1"),)),
                      ir.TimedInit(ir.NumberLit("10"), ir.Atom("open")),
                      ir.TimedInit(ir.NumberLit("20"), ir.Not(ir.Atom("at", (ir.Const("l1"),)))))


def test_either_derived_preferences_and_constraints_read_and_write_back():
    d = parse_domain("""(define (domain x) (:requirements :adl :derived-predicates :preferences :constraints)
      (:types a b) (:predicates (p ?v - (either a b)) (q ?v - a))
      (:constraints (and (always (forall (?v - a) (q ?v))) (within 5 (exists (?v - b) (p ?v)))))
      (:derived (q ?v - a) (p ?v))
      (:action act :parameters (?v - a) :precondition (preference pre (p ?v)) :effect (q ?v)))""")
    assert d.predicates[0].params[0].type == ir.Either(("a", "b"))
    assert isinstance(d.constraints.args[1], ir.Modal) and d.constraints.args[1].numbers == (ir.NumberLit("5"),)
    assert d.derived[0].predicate == "q"
    assert d.actions[0].precondition == ir.Preference("pre", ir.Atom("p", (ir.Var("?v"),)))
    text = write_domain(d)
    assert parse_domain(text) == d and write_domain(parse_domain(text)) == text


def test_deep_nesting_reads_and_writes_without_recursion_errors():
    depth = 3000
    goal = "(not " * depth + "(p)" + ")" * depth
    d = parse_domain("(define (domain deep) (:predicates (p)))")
    p = parse_problem(f"(define (problem q) (:domain deep) (:goal {goal}))", domain=d)
    text = write_problem(p)
    # Dataclass == recurses, so compare with the iterative differ.
    assert first_difference(p, parse_problem(text, domain=d)) is None
    assert write_problem(parse_problem(text, domain=d)) == text


def test_output_is_deterministic_and_idempotent():
    d = parse_domain(bw())
    assert write_domain(d) == write_domain(parse_domain(bw()))
    assert write_domain(parse_domain(write_domain(d))) == write_domain(d)


# --- the corpus -----------------------------------------------------------


@pytest.mark.parametrize("name,domain_file,problem_files", corpus_pairs(),
                         ids=[p[0] for p in corpus_pairs()])
def test_corpus_parse_write_parse_is_identity(name, domain_file, problem_files):
    d = parse_domain(domain_file.read_text(), str(domain_file))
    text = write_domain(d)
    assert parse_domain(text) == d
    assert write_domain(parse_domain(text)) == text
    for pf in problem_files:
        p = parse_problem(pf.read_text(), str(pf), d)
        ptext = write_problem(p)
        assert parse_problem(ptext, domain=d) == p
        assert write_problem(parse_problem(ptext, domain=d)) == ptext


# --- bad input: one clear located line each ---------------------------------

BAD_DOMAINS = [
    ("unbalanced", BW.replace("BODY", "(clear ?x)")[:-3],
     r"^bw\.pddl:5:3: error: unbalanced parentheses: this '\(' is never closed$"),
    ("stray paren", bw("(clear ?x))"),
     r"^bw\.pddl:7:47: error: unbalanced parentheses: this '\)' closes nothing$"),
    ("unknown section", bw().replace("(:types block)", "(:typez block)"),
     r"^bw\.pddl:3:3: error: unknown section ':typez'; expected one of :requirements, "),
    ("unknown action key", bw().replace(":precondition", ":precond"),
     r"^bw\.pddl:6:5: error: expected one of :parameters, :precondition, :effect in action "
     r"'stack', found ':precond'$"),
    ("unknown requirement", bw().replace(":strips", ":stirps"),
     r"^bw\.pddl:2:18: error: unknown requirement ':stirps'$"),
    ("undeclared predicate", bw("(onn ?x ?y)"),
     r"^bw\.pddl:6:36: error: undeclared predicate 'onn' \(declared: clear, on\)$"),
    ("undeclared variable", bw("(clear ?z)"),
     r"^bw\.pddl:6:42: error: undeclared variable '\?z' \(declared: \?x, \?y\)$"),
    ("undeclared type", bw().replace("(?x ?y - block)", "(?x ?y - blok)"),
     r"^bw\.pddl:5:39: error: undeclared type 'blok' \(declared: block, object\)$"),
    ("arity", bw("(on ?x)"),
     r"^bw\.pddl:6:35: error: predicate 'on' takes 2 arguments, found 1$"),
    ("duplicate predicate", bw().replace("(clear ?x - block))", "(clear ?x - block) (ON ?a ?b))"),
     r"^bw\.pddl:4:54: error: duplicate predicate 'ON' \(first declared at 4:16\)$"),
    ("duplicate parameter", bw().replace("(?x ?y - block)", "(?x ?x - block)"),
     r"^bw\.pddl:5:34: error: duplicate parameter '\?x' \(first declared at 5:31\)$"),
    ("duplicate section", bw().replace("(:types block)", "(:types block) (:types b2)"),
     r"^bw\.pddl:3:18: error: duplicate section :types$"),
    ("type cycle", bw().replace("(:types block)", "(:types block - thing thing - block)"),
     r"^bw\.pddl:3:3: error: type 'block' is its own supertype \(a cycle in :types\)$"),
    ("not arity", bw("(not (clear ?x) (clear ?y))"),
     r"^bw\.pddl:6:35: error: not takes 1 argument, found 2$"),
    ("empty file", "", r"^bw\.pddl:1:1: error: expected \(define \(domain NAME\) \.\.\.\), found an empty file$"),
    ("bad name", bw().replace("(:types block)", "(:types 9lives)"),
     r"^bw\.pddl:3:11: error: expected a type name \(a letter, then letters, digits, '-' or '_'\), "
     r"found '9lives'$"),
]


@pytest.mark.parametrize("label,text,message", BAD_DOMAINS, ids=[c[0] for c in BAD_DOMAINS])
def test_bad_domain_gives_one_located_line(label, text, message):
    with pytest.raises(PddlError, match=message) as info:
        parse_domain(text, "bw.pddl")
    assert "\n" not in str(info.value)


BAD_PROBLEMS = [
    ("wrong domain", "(define (problem p) (:domain other) (:objects a - block) (:init) (:goal (clear a)))",
     r"^p\.pddl:1:30: error: problem is for domain 'other', but the domain given is 'bw'$"),
    ("undeclared object", "(define (problem p) (:domain bw) (:objects a - block) (:init (clear b)) (:goal (clear a)))",
     r"^p\.pddl:1:69: error: undeclared constant or object 'b' \(declared: a\)$"),
    ("variable in init", "(define (problem p) (:domain bw) (:objects a - block) (:init (clear ?x)) (:goal (clear a)))",
     r"^p\.pddl:1:69: error: initial facts are ground: expected an object, found '\?x'$"),
    ("duplicate object", "(define (problem p) (:domain bw) (:objects a a - block) (:init) (:goal (clear a)))",
     r"^p\.pddl:1:46: error: duplicate object 'a' \(first declared at 1:44\)$"),
    ("arity in goal", "(define (problem p) (:domain bw) (:objects a - block) (:init) (:goal (on a)))",
     r"^p\.pddl:1:70: error: predicate 'on' takes 2 arguments, found 1$"),
    ("no domain section", "(define (problem p) (:objects a - block))",
     r"^p\.pddl:1:1: error: expected a \(:domain NAME\) section, found none$"),
]


@pytest.mark.parametrize("label,text,message", BAD_PROBLEMS, ids=[c[0] for c in BAD_PROBLEMS])
def test_bad_problem_gives_one_located_line(label, text, message):
    with pytest.raises(PddlError, match=message):
        parse_problem(text, "p.pddl", parse_domain(bw()))


def test_a_derived_predicate_must_be_declared_and_keep_its_arity():
    undeclared = "(define (domain d) (:predicates (q)) (:derived (r ?x) (q)))"
    wrong_arity = "(define (domain d) (:predicates (q) (r ?x ?y)) (:derived (r ?x) (q)))"
    with pytest.raises(PddlError, match=r"^d\.pddl:1:49: error: derived predicate 'r' is not "
                                        r"declared in :predicates"):
        parse_domain(undeclared, "d.pddl")
    with pytest.raises(PddlError, match=r"^d\.pddl:1:58: error: derived predicate 'r' is declared "
                                        r"with 2 parameters, found 1$"):
        parse_domain(wrong_arity, "d.pddl")


def test_the_domain_reference_of_a_problem_is_spelled_as_the_domain_declares_it():
    d = parse_domain(bw())
    p = parse_problem("(define (problem p) (:domain BW) (:objects a - block) (:goal (clear a)))", domain=d)
    assert p.domain_name == "bw"
