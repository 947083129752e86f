; A shop robot restocks shelves.  Products arrive in sealed cartons that
; stand in the stockroom or in an aisle; the robot cuts a carton open,
; takes the products out one by one, walks to the aisle where the target
; shelf is, and puts each product on the shelf.  Cartons are too heavy to
; move and shelves stay where they are.
(define (domain shelf-stocking)
  (:requirements :strips :typing)
  (:types
    canned-good cereal-box drink-bottle - product
    aisle stockroom - area
    robot product carton shelf area)
  (:predicates
    (robot-in ?r - robot ?a - area)
    (carton-in ?c - carton ?a - area)
    (shelf-in ?s - shelf ?a - area)
    (sealed ?c - carton)
    (opened ?c - carton)
    (in-carton ?p - product ?c - carton)
    (holding ?r - robot ?p - product)
    (hand-free ?r - robot)
    (on-shelf ?p - product ?s - shelf))

  (:action walk
    :parameters (?r - robot ?from - area ?to - area)
    :precondition (robot-in ?r ?from)
    :effect (and (robot-in ?r ?to)
                 (not (robot-in ?r ?from))))

  (:action cut-open
    :parameters (?r - robot ?c - carton ?a - area)
    :precondition (and (robot-in ?r ?a) (carton-in ?c ?a) (sealed ?c) (hand-free ?r))
    :effect (and (opened ?c)
                 (not (sealed ?c))))

  (:action unpack
    :parameters (?r - robot ?p - product ?c - carton ?a - area)
    :precondition (and (robot-in ?r ?a) (carton-in ?c ?a) (opened ?c)
                       (in-carton ?p ?c) (hand-free ?r))
    :effect (and (holding ?r ?p)
                 (not (in-carton ?p ?c))
                 (not (hand-free ?r))))

  (:action shelve
    :parameters (?r - robot ?p - product ?s - shelf ?a - area)
    :precondition (and (robot-in ?r ?a) (shelf-in ?s ?a) (holding ?r ?p))
    :effect (and (on-shelf ?p ?s)
                 (hand-free ?r)
                 (not (holding ?r ?p)))))
