; Moving house: six items over two boxes of 12 kg each.  The vase and the
; wine glasses are fragile; the pan, the iron, the kettle and the toolbox
; are sturdy.  Everything must be stowed in some box and both boxes sealed;
; the weights force a split (18.5 kg in all).
(define (problem packing-p02)
  (:domain packing)
  (:objects
    vase wine-glasses pan iron kettle toolbox - item
    box-a box-b - box)
  (:init
    (loose vase) (fragile vase) (= (weight vase) 2)
    (loose wine-glasses) (fragile wine-glasses) (= (weight wine-glasses) 1.5)
    (loose pan) (sturdy pan) (= (weight pan) 3)
    (loose iron) (sturdy iron) (= (weight iron) 2)
    (loose kettle) (sturdy kettle) (= (weight kettle) 1)
    (loose toolbox) (sturdy toolbox) (= (weight toolbox) 9)
    (box-open box-a) (= (load box-a) 0) (= (max-load box-a) 12)
    (box-open box-b) (= (load box-b) 0) (= (max-load box-b) 12))
  (:goal (and
    (stowed vase) (stowed wine-glasses) (stowed pan)
    (stowed iron) (stowed kettle) (stowed toolbox)
    (sealed box-a) (sealed box-b))))
