; Four blocks in one tower, reversed.
(define (problem p02)
  (:domain blocksworld)
  (:objects a b c d - block panda - robot)
  (:init (on a b) (on b c) (on c d) (ontable d) (clear a) (handempty panda))
  (:goal (and (on d c) (on c b) (on b a))))
