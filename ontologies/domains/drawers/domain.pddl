; A one-handed robot opens and closes drawers and cabinets and moves small
; household items between work surfaces and the inside of those storage
; units.  A unit must be open to put something in or take something out,
; and the hand must be empty to pull a handle or push a door shut.
(define (domain drawers)
  (:requirements :strips :typing)
  (:types
    drawer cabinet - storage-unit
    robot item storage-unit surface)
  (:predicates
    (is-open ?u - storage-unit)
    (is-closed ?u - storage-unit)
    (inside ?i - item ?u - storage-unit)
    (on-surface ?i - item ?s - surface)
    (holding ?r - robot ?i - item)
    (hand-free ?r - robot))

  (:action open-unit
    :parameters (?r - robot ?u - storage-unit)
    :precondition (and (is-closed ?u) (hand-free ?r))
    :effect (and (is-open ?u)
                 (not (is-closed ?u))))

  (:action close-unit
    :parameters (?r - robot ?u - storage-unit)
    :precondition (and (is-open ?u) (hand-free ?r))
    :effect (and (is-closed ?u)
                 (not (is-open ?u))))

  (:action pick-from-surface
    :parameters (?r - robot ?i - item ?s - surface)
    :precondition (and (on-surface ?i ?s) (hand-free ?r))
    :effect (and (holding ?r ?i)
                 (not (on-surface ?i ?s))
                 (not (hand-free ?r))))

  (:action place-on-surface
    :parameters (?r - robot ?i - item ?s - surface)
    :precondition (holding ?r ?i)
    :effect (and (on-surface ?i ?s)
                 (hand-free ?r)
                 (not (holding ?r ?i))))

  (:action put-inside
    :parameters (?r - robot ?i - item ?u - storage-unit)
    :precondition (and (holding ?r ?i) (is-open ?u))
    :effect (and (inside ?i ?u)
                 (hand-free ?r)
                 (not (holding ?r ?i))))

  (:action take-out
    :parameters (?r - robot ?i - item ?u - storage-unit)
    :precondition (and (inside ?i ?u) (is-open ?u) (hand-free ?r))
    :effect (and (holding ?r ?i)
                 (not (inside ?i ?u))
                 (not (hand-free ?r)))))
