; Dice a tomato from the fridge and serve it raw on the plate on the counter.
(define (problem kitchen-p01)
  (:domain kitchen)
  (:objects
    chef - robot
    tomato1 - ingredient
    plate1 - plate
    fridge - storage
    board1 - cutting-board
    hob - stove
    worktop - counter)
  (:init
    (robot-at chef worktop)
    (hands-free chef)
    (ingredient-at tomato1 fridge)
    (raw tomato1)
    (plate-at plate1 worktop))
  (:goal (and
    (chopped tomato1)
    (served tomato1 plate1))))
