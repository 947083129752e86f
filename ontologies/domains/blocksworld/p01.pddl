; Three blocks: red on blue, green alone.  Build green-blue-red from the bottom up.
(define (problem blocksworld-p01)
  (:domain blocksworld)
  (:objects
    arm - robot
    red blue green - block)
  (:init
    (handempty arm)
    (ontable blue)
    (on red blue)
    (clear red)
    (ontable green)
    (clear green))
  (:goal (and
    (on blue green)
    (on red blue))))
