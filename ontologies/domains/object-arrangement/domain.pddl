; A robot arm arranges household objects on a table: it picks them up from
; places (table areas, a shelf), sets them down elsewhere, and puts them into
; or takes them out of containers such as a bowl, a basket or a box.
(define (domain object-arrangement)
  (:requirements :strips :typing)
  (:types
    food cutlery dish - item
    fruit vegetable - food
    apple banana orange lemon pear - fruit
    carrot tomato cucumber - vegetable
    fork knife spoon - cutlery
    plate cup mug - dish
    bowl basket box - container
    table-area shelf - location
    arm item container location)
  (:predicates
    (on ?i - item ?l - location)
    (in ?i - item ?c - container)
    (holding ?a - arm ?i - item)
    (handempty ?a - arm))

  (:action pick
    :parameters (?a - arm ?i - item ?l - location)
    :precondition (and (on ?i ?l) (handempty ?a))
    :effect (and (holding ?a ?i)
                 (not (on ?i ?l))
                 (not (handempty ?a))))

  (:action place
    :parameters (?a - arm ?i - item ?l - location)
    :precondition (holding ?a ?i)
    :effect (and (on ?i ?l)
                 (handempty ?a)
                 (not (holding ?a ?i))))

  (:action put-in
    :parameters (?a - arm ?i - item ?c - container)
    :precondition (holding ?a ?i)
    :effect (and (in ?i ?c)
                 (handempty ?a)
                 (not (holding ?a ?i))))

  (:action take-out
    :parameters (?a - arm ?i - item ?c - container)
    :precondition (and (in ?i ?c) (handempty ?a))
    :effect (and (holding ?a ?i)
                 (not (in ?i ?c))
                 (not (handempty ?a)))))
