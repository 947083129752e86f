; A mixed scene: fruit goes to the basket (one lemon starts in the box),
; cutlery goes to the box, the vegetables go to the bowl and the mug and
; the plate go up on the shelf.
(define (problem object-arrangement-p02)
  (:domain object-arrangement)
  (:objects
    arm1 - arm
    apple1 apple2 - apple
    pear1 - pear
    lemon1 - lemon
    tomato1 - tomato
    cucumber1 - cucumber
    fork1 - fork
    knife1 - knife
    spoon1 - spoon
    mug1 - mug
    plate1 - plate
    basket1 - basket
    box1 - box
    bowl1 - bowl
    table-left table-right - table-area
    shelf1 - shelf)
  (:init
    (handempty arm1)
    (on apple1 table-left)
    (on apple2 table-right)
    (on pear1 table-right)
    (in lemon1 box1)
    (on tomato1 table-left)
    (on cucumber1 table-left)
    (on fork1 table-right)
    (on knife1 table-left)
    (in spoon1 bowl1)
    (on mug1 table-right)
    (on plate1 table-left))
  (:goal (and
    (in apple1 basket1)
    (in apple2 basket1)
    (in pear1 basket1)
    (in lemon1 basket1)
    (in fork1 box1)
    (in knife1 box1)
    (in spoon1 box1)
    (in tomato1 bowl1)
    (in cucumber1 bowl1)
    (on mug1 shelf1)
    (on plate1 shelf1))))
