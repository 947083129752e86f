; A kitchen robot fetches ingredients from storage, chops them on a cutting
; board, cooks them on the stove and serves them onto plates.  It moves
; between kitchen stations and holds one ingredient at a time.
(define (domain kitchen)
  (:requirements :strips :typing)
  (:types
    storage cutting-board stove counter - station
    robot ingredient plate station)
  (:predicates
    (robot-at ?r - robot ?s - station)
    (ingredient-at ?i - ingredient ?s - station)
    (plate-at ?p - plate ?s - station)
    (holding ?r - robot ?i - ingredient)
    (hands-free ?r - robot)
    (raw ?i - ingredient)
    (chopped ?i - ingredient)
    (cooked ?i - ingredient)
    (served ?i - ingredient ?p - plate))

  (:action go
    :parameters (?r - robot ?from - station ?to - station)
    :precondition (robot-at ?r ?from)
    :effect (and (robot-at ?r ?to)
                 (not (robot-at ?r ?from))))

  (:action take
    :parameters (?r - robot ?i - ingredient ?s - station)
    :precondition (and (robot-at ?r ?s) (ingredient-at ?i ?s) (hands-free ?r))
    :effect (and (holding ?r ?i)
                 (not (ingredient-at ?i ?s))
                 (not (hands-free ?r))))

  (:action put
    :parameters (?r - robot ?i - ingredient ?s - station)
    :precondition (and (robot-at ?r ?s) (holding ?r ?i))
    :effect (and (ingredient-at ?i ?s)
                 (hands-free ?r)
                 (not (holding ?r ?i))))

  ; Chopping needs both hands (knife and ingredient) and a raw ingredient.
  (:action chop
    :parameters (?r - robot ?i - ingredient ?b - cutting-board)
    :precondition (and (robot-at ?r ?b) (ingredient-at ?i ?b)
                       (hands-free ?r) (raw ?i))
    :effect (chopped ?i))

  (:action cook
    :parameters (?r - robot ?i - ingredient ?s - stove)
    :precondition (and (robot-at ?r ?s) (ingredient-at ?i ?s)
                       (hands-free ?r) (raw ?i))
    :effect (and (cooked ?i)
                 (not (raw ?i))))

  (:action serve
    :parameters (?r - robot ?i - ingredient ?p - plate ?s - station)
    :precondition (and (robot-at ?r ?s) (plate-at ?p ?s) (holding ?r ?i))
    :effect (and (served ?i ?p)
                 (hands-free ?r)
                 (not (holding ?r ?i)))))
