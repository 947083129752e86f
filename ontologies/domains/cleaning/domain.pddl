; A cleaning robot goes from area to area, wipes dirty surfaces, picks up
; litter and throws it into a waste bin, and empties a bin by taking its
; bag out, which disposes of every piece of litter in it at once.  It
; needs a free gripper to wipe or to empty a bin.
(define (domain cleaning)
  (:requirements :strips :typing :conditional-effects)
  (:types
    tabletop countertop desk - surface
    wrapper paper-scrap drink-can - litter
    robot area surface litter waste-bin)
  (:predicates
    (robot-at ?r - robot ?a - area)
    (surface-in ?s - surface ?a - area)
    (bin-in ?b - waste-bin ?a - area)
    (dirty ?s - surface)
    (clean ?s - surface)
    (litter-at ?l - litter ?a - area)
    (holding ?r - robot ?l - litter)
    (gripper-free ?r - robot)
    (in-bin ?l - litter ?b - waste-bin)
    (bin-empty ?b - waste-bin)
    (disposed ?l - litter))

  (:action go
    :parameters (?r - robot ?from - area ?to - area)
    :precondition (robot-at ?r ?from)
    :effect (and (robot-at ?r ?to)
                 (not (robot-at ?r ?from))))

  (:action wipe
    :parameters (?r - robot ?s - surface ?a - area)
    :precondition (and (robot-at ?r ?a) (surface-in ?s ?a) (dirty ?s) (gripper-free ?r))
    :effect (and (clean ?s)
                 (not (dirty ?s))))

  (:action pick-up-litter
    :parameters (?r - robot ?l - litter ?a - area)
    :precondition (and (robot-at ?r ?a) (litter-at ?l ?a) (gripper-free ?r))
    :effect (and (holding ?r ?l)
                 (not (litter-at ?l ?a))
                 (not (gripper-free ?r))))

  (:action throw-away
    :parameters (?r - robot ?l - litter ?b - waste-bin ?a - area)
    :precondition (and (robot-at ?r ?a) (bin-in ?b ?a) (holding ?r ?l))
    :effect (and (in-bin ?l ?b)
                 (gripper-free ?r)
                 (not (holding ?r ?l))
                 (not (bin-empty ?b))))

  (:action empty-bin
    :parameters (?r - robot ?b - waste-bin ?a - area)
    :precondition (and (robot-at ?r ?a) (bin-in ?b ?a) (gripper-free ?r))
    :effect (and (bin-empty ?b)
                 (forall (?l - litter)
                   (when (in-bin ?l ?b)
                     (and (disposed ?l)
                          (not (in-bin ?l ?b))))))))
