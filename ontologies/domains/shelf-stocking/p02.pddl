; A delivery of two cartons: one in the stockroom holds cereal and a can,
; one already in the drinks aisle holds bottles.  Cereal goes to the top
; shelf of the breakfast aisle, the can to its bottom shelf, the bottles to
; the drinks shelf.  A third sealed carton is for tomorrow and stays shut.
(define (problem shelf-stocking-p02)
  (:domain shelf-stocking)
  (:objects
    stocker - robot
    cornflakes muesli - cereal-box
    beans1 - canned-good
    water1 water2 cola1 - drink-bottle
    spare-can - canned-good
    carton1 carton2 carton3 - carton
    top-shelf bottom-shelf drinks-shelf - shelf
    breakfast-aisle drinks-aisle - aisle
    backroom - stockroom)
  (:init
    (robot-in stocker breakfast-aisle)
    (hand-free stocker)
    (carton-in carton1 backroom) (sealed carton1)
    (in-carton cornflakes carton1) (in-carton muesli carton1) (in-carton beans1 carton1)
    (carton-in carton2 drinks-aisle) (sealed carton2)
    (in-carton water1 carton2) (in-carton water2 carton2) (in-carton cola1 carton2)
    (carton-in carton3 backroom) (sealed carton3)
    (in-carton spare-can carton3)
    (shelf-in top-shelf breakfast-aisle)
    (shelf-in bottom-shelf breakfast-aisle)
    (shelf-in drinks-shelf drinks-aisle))
  (:goal (and
    (on-shelf cornflakes top-shelf)
    (on-shelf muesli top-shelf)
    (on-shelf beans1 bottom-shelf)
    (on-shelf water1 drinks-shelf)
    (on-shelf water2 drinks-shelf)
    (on-shelf cola1 drinks-shelf)
    (sealed carton3))))
