; Chop and fry an onion and a pepper, cook an egg whole, and serve all
; three on one plate; a carrot in the pantry is not needed.
(define (problem kitchen-p02)
  (:domain kitchen)
  (:objects
    chef - robot
    onion1 pepper1 egg1 carrot1 - ingredient
    plate1 - plate
    fridge pantry - storage
    board1 - cutting-board
    hob - stove
    worktop - counter)
  (:init
    (robot-at chef worktop)
    (hands-free chef)
    (ingredient-at onion1 pantry) (raw onion1)
    (ingredient-at pepper1 fridge) (raw pepper1)
    (ingredient-at egg1 fridge) (raw egg1)
    (ingredient-at carrot1 pantry) (raw carrot1)
    (plate-at plate1 worktop))
  (:goal (and
    (chopped onion1) (cooked onion1) (served onion1 plate1)
    (chopped pepper1) (cooked pepper1) (served pepper1 plate1)
    (cooked egg1) (served egg1 plate1))))
