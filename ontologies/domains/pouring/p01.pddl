; A jug holds 700 ml of orange juice; pour at least 200 ml into each of two
; empty 250 ml glasses.
(define (problem pouring-p01)
  (:domain pouring)
  (:objects
    jug1 - jug
    glass1 glass2 - glass
    juice - liquid)
  (:init
    (contains jug1 juice)
    (= (amount jug1) 700) (= (capacity jug1) 1000)
    (empty glass1) (= (amount glass1) 0) (= (capacity glass1) 250)
    (empty glass2) (= (amount glass2) 0) (= (capacity glass2) 250))
  (:goal (and
    (contains glass1 juice) (>= (amount glass1) 200)
    (contains glass2 juice) (>= (amount glass2) 200))))
