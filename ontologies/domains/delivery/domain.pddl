; A mobile robot delivers parcels between the rooms of a building.  Rooms
; are joined by doors; a locked door must be unlocked with its own key
; before the robot can drive through it.  Keys and parcels lie in rooms and
; the robot can carry any number of them in its cargo tray.
(define (domain delivery)
  (:requirements :strips :typing)
  (:types
    parcel key - carryable
    robot room door carryable)
  (:predicates
    (robot-in ?r - robot ?rm - room)
    (item-in ?x - carryable ?rm - room)
    (carrying ?r - robot ?x - carryable)
    (connects ?d - door ?from - room ?to - room)
    (locked ?d - door)
    (unlocked ?d - door)
    (opens ?k - key ?d - door))

  (:action drive-through
    :parameters (?r - robot ?d - door ?from - room ?to - room)
    :precondition (and (robot-in ?r ?from) (connects ?d ?from ?to) (unlocked ?d))
    :effect (and (robot-in ?r ?to)
                 (not (robot-in ?r ?from))))

  (:action unlock
    :parameters (?r - robot ?d - door ?k - key ?from - room ?to - room)
    :precondition (and (robot-in ?r ?from) (connects ?d ?from ?to)
                       (locked ?d) (carrying ?r ?k) (opens ?k ?d))
    :effect (and (unlocked ?d)
                 (not (locked ?d))))

  (:action load
    :parameters (?r - robot ?x - carryable ?rm - room)
    :precondition (and (robot-in ?r ?rm) (item-in ?x ?rm))
    :effect (and (carrying ?r ?x)
                 (not (item-in ?x ?rm))))

  (:action unload
    :parameters (?r - robot ?x - carryable ?rm - room)
    :precondition (and (robot-in ?r ?rm) (carrying ?r ?x))
    :effect (and (item-in ?x ?rm)
                 (not (carrying ?r ?x)))))
