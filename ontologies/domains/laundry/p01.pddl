; Two dirty shirts in the hamper: wash, dry and fold them.
(define (problem laundry-p01)
  (:domain laundry)
  (:objects
    helper - robot
    shirt1 shirt2 - shirt
    washer1 - washing-machine
    dryer1 - dryer
    hamper1 - hamper
    table1 - folding-table)
  (:init
    (hands-free helper)
    (at-spot shirt1 hamper1) (dirty shirt1) (dry shirt1)
    (at-spot shirt2 hamper1) (dirty shirt2) (dry shirt2))
  (:goal (and
    (folded shirt1)
    (folded shirt2))))
