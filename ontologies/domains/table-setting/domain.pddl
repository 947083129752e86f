; A robot lays the dining table for a meal.  It fetches tableware from
; storage (a sideboard, a cupboard, a dish rack) one piece at a time and
; lays it at a seat: the plate first, then cutlery and a glass beside it.
; A seat's setting is complete once it has a plate, a fork, a knife and a
; glass.
(define (domain table-setting)
  (:requirements :strips :typing)
  (:types
    plate glass cutlery-piece - tableware
    fork knife spoon - cutlery-piece
    robot tableware storage seat)
  (:predicates
    (stored ?t - tableware ?s - storage)
    (carrying ?r - robot ?t - tableware)
    (hand-empty ?r - robot)
    (laid ?t - tableware ?s - seat)
    (no-plate ?s - seat)
    (has-plate ?s - seat)
    (setting-complete ?s - seat))

  (:action fetch
    :parameters (?r - robot ?t - tableware ?st - storage)
    :precondition (and (stored ?t ?st) (hand-empty ?r))
    :effect (and (carrying ?r ?t)
                 (not (stored ?t ?st))
                 (not (hand-empty ?r))))

  (:action lay-plate
    :parameters (?r - robot ?p - plate ?s - seat)
    :precondition (and (carrying ?r ?p) (no-plate ?s))
    :effect (and (laid ?p ?s)
                 (has-plate ?s)
                 (hand-empty ?r)
                 (not (no-plate ?s))
                 (not (carrying ?r ?p))))

  (:action lay-cutlery
    :parameters (?r - robot ?c - cutlery-piece ?s - seat)
    :precondition (and (carrying ?r ?c) (has-plate ?s))
    :effect (and (laid ?c ?s)
                 (hand-empty ?r)
                 (not (carrying ?r ?c))))

  (:action lay-glass
    :parameters (?r - robot ?g - glass ?s - seat)
    :precondition (and (carrying ?r ?g) (has-plate ?s))
    :effect (and (laid ?g ?s)
                 (hand-empty ?r)
                 (not (carrying ?r ?g))))

  (:action check-setting
    :parameters (?s - seat ?p - plate ?f - fork ?k - knife ?g - glass)
    :precondition (and (laid ?p ?s) (laid ?f ?s) (laid ?k ?s) (laid ?g ?s))
    :effect (setting-complete ?s)))
