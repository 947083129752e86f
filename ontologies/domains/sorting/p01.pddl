; Four coloured bricks on the conveyor, three colour-labelled bins.
(define (problem sorting-p01)
  (:domain sorting)
  (:objects
    sorter - robot
    brick1 brick2 brick3 brick4 - piece
    red-bin blue-bin green-bin - bin
    conveyor - spot)
  (:init
    (gripper-empty sorter)
    (piece-at brick1 conveyor) (has-colour brick1 red)
    (piece-at brick2 conveyor) (has-colour brick2 blue)
    (piece-at brick3 conveyor) (has-colour brick3 red)
    (piece-at brick4 conveyor) (has-colour brick4 green)
    (bin-for-colour red-bin red)
    (bin-for-colour blue-bin blue)
    (bin-for-colour green-bin green))
  (:goal (and
    (sorted-by-colour brick1)
    (sorted-by-colour brick2)
    (sorted-by-colour brick3)
    (sorted-by-colour brick4))))
