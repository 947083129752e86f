; Two robot arms share the table: split a four-block tower into two towers of two.
(define (problem blocksworld-p03)
  (:domain blocksworld)
  (:objects
    left-arm right-arm - robot
    a b c d - block)
  (:init
    (handempty left-arm)
    (handempty right-arm)
    (ontable a) (on b a) (on c b) (on d c) (clear d))
  (:goal (and
    (ontable c) (on d c)
    (ontable b) (on a b))))
