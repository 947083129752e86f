; A robot pours liquids between vessels of known capacity.  A pour either
; empties the source completely into the target (when it all fits) or
; fills the target to the brim and leaves the rest in the source.  Each
; vessel holds one liquid at a time; water can also be drawn from the tap
; and any vessel can be tipped out into the sink.  Amounts are in millilitres.
(define (domain pouring)
  (:requirements :typing :numeric-fluents :disjunctive-preconditions :equality)
  (:types
    jug glass bottle mug pot - vessel
    vessel liquid)
  (:constants
    water - liquid)
  (:predicates
    (contains ?v - vessel ?l - liquid)
    (empty ?v - vessel))
  (:functions
    (amount ?v - vessel)
    (capacity ?v - vessel))

  (:action pour-all
    :parameters (?from - vessel ?to - vessel ?l - liquid)
    :precondition (and (not (= ?from ?to))
                       (contains ?from ?l)
                       (or (contains ?to ?l) (empty ?to))
                       (> (amount ?from) 0)
                       (<= (+ (amount ?to) (amount ?from)) (capacity ?to)))
    :effect (and (increase (amount ?to) (amount ?from))
                 (assign (amount ?from) 0)
                 (contains ?to ?l)
                 (not (empty ?to))
                 (not (contains ?from ?l))
                 (empty ?from)))

  (:action pour-until-full
    :parameters (?from - vessel ?to - vessel ?l - liquid)
    :precondition (and (not (= ?from ?to))
                       (contains ?from ?l)
                       (or (contains ?to ?l) (empty ?to))
                       (< (amount ?to) (capacity ?to))
                       (> (+ (amount ?to) (amount ?from)) (capacity ?to)))
    :effect (and (decrease (amount ?from) (- (capacity ?to) (amount ?to)))
                 (assign (amount ?to) (capacity ?to))
                 (contains ?to ?l)
                 (not (empty ?to))))

  (:action fill-at-tap
    :parameters (?v - vessel)
    :precondition (and (or (empty ?v) (contains ?v water))
                       (< (amount ?v) (capacity ?v)))
    :effect (and (assign (amount ?v) (capacity ?v))
                 (contains ?v water)
                 (not (empty ?v))))

  (:action tip-into-sink
    :parameters (?v - vessel ?l - liquid)
    :precondition (contains ?v ?l)
    :effect (and (assign (amount ?v) 0)
                 (not (contains ?v ?l))
                 (empty ?v))))
