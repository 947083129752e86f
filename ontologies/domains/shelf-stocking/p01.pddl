; A sealed carton of three soup cans in the stockroom; the cans go on the
; middle shelf of the canned-food aisle.
(define (problem shelf-stocking-p01)
  (:domain shelf-stocking)
  (:objects
    stocker - robot
    soup1 soup2 soup3 - canned-good
    carton1 - carton
    middle-shelf - shelf
    canned-aisle - aisle
    backroom - stockroom)
  (:init
    (robot-in stocker backroom)
    (hand-free stocker)
    (carton-in carton1 backroom)
    (sealed carton1)
    (in-carton soup1 carton1) (in-carton soup2 carton1) (in-carton soup3 carton1)
    (shelf-in middle-shelf canned-aisle))
  (:goal (and
    (on-shelf soup1 middle-shelf)
    (on-shelf soup2 middle-shelf)
    (on-shelf soup3 middle-shelf))))
