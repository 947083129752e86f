; Measure exactly 4 litres of water in the empty 5 litre jug with the
; help of the tap, the sink and the other vessels (a 3 litre jug, a full
; 1 litre milk bottle); also tip the old tea in the mug into the sink and
; give the mug at least 250 ml of milk.
(define (problem pouring-p02)
  (:domain pouring)
  (:objects
    big-jug small-jug - jug
    milk-bottle - bottle
    mug1 - mug
    milk tea - liquid)
  (:init
    (empty big-jug) (= (amount big-jug) 0) (= (capacity big-jug) 5000)
    (empty small-jug) (= (amount small-jug) 0) (= (capacity small-jug) 3000)
    (contains milk-bottle milk) (= (amount milk-bottle) 1000) (= (capacity milk-bottle) 1000)
    (contains mug1 tea) (= (amount mug1) 100) (= (capacity mug1) 300))
  (:goal (and
    (= (amount big-jug) 4000)
    (contains mug1 milk)
    (>= (amount mug1) 250))))
