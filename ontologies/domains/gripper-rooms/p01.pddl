; Two balls in the kitchen; bring both to the living room in one trip.
(define (problem gripper-rooms-p01)
  (:domain gripper-rooms)
  (:objects
    robby - robot
    left-hand right-hand - hand
    kitchen living-room - room
    red-ball blue-ball - thing)
  (:init
    (robot-in robby kitchen)
    (hand-of left-hand robby) (hand-of right-hand robby)
    (free left-hand) (free right-hand)
    (thing-in red-ball kitchen)
    (thing-in blue-ball kitchen))
  (:goal (and
    (thing-in red-ball living-room)
    (thing-in blue-ball living-room))))
