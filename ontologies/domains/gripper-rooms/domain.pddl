; A robot with two hands walks between rooms, carrying at most one thing in
; each hand.  Every room can be reached directly from every other one.
(define (domain gripper-rooms)
  (:requirements :strips :typing)
  (:types
    robot
    hand
    room
    thing)
  (:predicates
    (robot-in ?r - robot ?rm - room)
    (thing-in ?t - thing ?rm - room)
    (hand-of ?h - hand ?r - robot)
    (free ?h - hand)
    (carrying ?h - hand ?t - thing))

  (:action walk
    :parameters (?r - robot ?from - room ?to - room)
    :precondition (robot-in ?r ?from)
    :effect (and (robot-in ?r ?to)
                 (not (robot-in ?r ?from))))

  (:action grasp
    :parameters (?r - robot ?h - hand ?t - thing ?rm - room)
    :precondition (and (hand-of ?h ?r) (free ?h)
                       (robot-in ?r ?rm) (thing-in ?t ?rm))
    :effect (and (carrying ?h ?t)
                 (not (free ?h))
                 (not (thing-in ?t ?rm))))

  (:action release
    :parameters (?r - robot ?h - hand ?t - thing ?rm - room)
    :precondition (and (hand-of ?h ?r) (carrying ?h ?t) (robot-in ?r ?rm))
    :effect (and (thing-in ?t ?rm)
                 (free ?h)
                 (not (carrying ?h ?t)))))
