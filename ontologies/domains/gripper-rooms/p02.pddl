; Three rooms, six things: books from the study go to the lounge, toys from
; the lounge go to the bedroom, the lamp stays where it is.
(define (problem gripper-rooms-p02)
  (:domain gripper-rooms)
  (:objects
    robby - robot
    left-hand right-hand - hand
    study lounge bedroom - room
    book1 book2 book3 teddy toy-car lamp - thing)
  (:init
    (robot-in robby lounge)
    (hand-of left-hand robby) (hand-of right-hand robby)
    (free left-hand) (free right-hand)
    (thing-in book1 study)
    (thing-in book2 study)
    (thing-in book3 study)
    (thing-in teddy lounge)
    (thing-in toy-car lounge)
    (thing-in lamp study))
  (:goal (and
    (thing-in book1 lounge)
    (thing-in book2 lounge)
    (thing-in book3 lounge)
    (thing-in teddy bedroom)
    (thing-in toy-car bedroom)
    (thing-in lamp study))))
