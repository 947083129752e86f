; A mixed load: jeans, socks and a towel from the hamper are washed, dried,
; folded and put on the linen shelf; a towel left wet in the washing
; machine only needs drying and folding; a clean shirt already on the
; folding table just gets folded.
(define (problem laundry-p02)
  (:domain laundry)
  (:objects
    helper - robot
    jeans1 - trousers
    sock1 sock2 - sock
    towel1 towel2 - towel
    shirt1 - shirt
    washer1 - washing-machine
    dryer1 - dryer
    hamper1 - hamper
    table1 - folding-table
    shelf1 - linen-shelf)
  (:init
    (hands-free helper)
    (at-spot jeans1 hamper1) (dirty jeans1) (dry jeans1)
    (at-spot sock1 hamper1) (dirty sock1) (dry sock1)
    (at-spot sock2 hamper1) (dirty sock2) (dry sock2)
    (at-spot towel1 hamper1) (dirty towel1) (dry towel1)
    (in-appliance towel2 washer1) (clean towel2) (wet towel2)
    (at-spot shirt1 table1) (clean shirt1) (dry shirt1))
  (:goal (and
    (folded jeans1) (at-spot jeans1 shelf1)
    (folded sock1) (at-spot sock1 shelf1)
    (folded sock2) (at-spot sock2 shelf1)
    (folded towel1) (at-spot towel1 shelf1)
    (folded towel2) (at-spot towel2 shelf1)
    (folded shirt1))))
