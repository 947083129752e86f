; Three blocks: red on blue, green on the table; build green-red-blue.
(define (problem p01)
  (:domain blocksworld)
  (:objects red blue green - block panda - robot)
  (:init (on red blue) (ontable blue) (ontable green)
         (clear red) (clear green) (handempty panda))
  (:goal (and (on green red) (on red blue))))
