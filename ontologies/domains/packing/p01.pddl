; Three books (4, 3 and 2.5 kg) go into one carton that takes 10 kg, then seal it.
(define (problem packing-p01)
  (:domain packing)
  (:objects
    atlas novel cookbook - item
    carton1 - box)
  (:init
    (loose atlas) (sturdy atlas) (= (weight atlas) 4)
    (loose novel) (sturdy novel) (= (weight novel) 3)
    (loose cookbook) (sturdy cookbook) (= (weight cookbook) 2.5)
    (box-open carton1) (= (load carton1) 0) (= (max-load carton1) 10))
  (:goal (and
    (packed atlas carton1)
    (packed novel carton1)
    (packed cookbook carton1)
    (sealed carton1))))
