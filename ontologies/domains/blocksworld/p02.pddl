; Six blocks in two towers; reverse the first tower and merge the second under it.
(define (problem blocksworld-p02)
  (:domain blocksworld)
  (:objects
    arm - robot
    b1 b2 b3 b4 b5 b6 - block)
  (:init
    (handempty arm)
    (ontable b1) (on b2 b1) (on b3 b2) (clear b3)
    (ontable b4) (on b5 b4) (on b6 b5) (clear b6))
  (:goal (and
    (ontable b6)
    (on b5 b6)
    (on b4 b5)
    (on b3 b4)
    (on b2 b3)
    (on b1 b2))))
