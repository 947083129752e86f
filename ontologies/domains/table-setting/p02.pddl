; Dinner for four.  Plates and glasses are in the cupboard, cutlery in the
; dish rack; one seat already has its plate.  The two seats at the head and
; foot of the table also get a dessert spoon.
(define (problem table-setting-p02)
  (:domain table-setting)
  (:objects
    waiter - robot
    plate1 plate2 plate3 plate4 - plate
    fork1 fork2 fork3 fork4 - fork
    knife1 knife2 knife3 knife4 - knife
    spoon1 spoon2 - spoon
    glass1 glass2 glass3 glass4 - glass
    cupboard dish-rack - storage
    seat-head seat-foot seat-left seat-right - seat)
  (:init
    (hand-empty waiter)
    (laid plate1 seat-left) (has-plate seat-left)
    (no-plate seat-head) (no-plate seat-foot) (no-plate seat-right)
    (stored plate2 cupboard) (stored plate3 cupboard) (stored plate4 cupboard)
    (stored glass1 cupboard) (stored glass2 cupboard)
    (stored glass3 cupboard) (stored glass4 cupboard)
    (stored fork1 dish-rack) (stored fork2 dish-rack)
    (stored fork3 dish-rack) (stored fork4 dish-rack)
    (stored knife1 dish-rack) (stored knife2 dish-rack)
    (stored knife3 dish-rack) (stored knife4 dish-rack)
    (stored spoon1 dish-rack) (stored spoon2 dish-rack))
  (:goal (and
    (setting-complete seat-head)
    (setting-complete seat-foot)
    (setting-complete seat-left)
    (setting-complete seat-right)
    (laid spoon1 seat-head)
    (laid spoon2 seat-foot))))
