; A warehouse patrol: five checkpoints on a loop with a dock at the
; entrance and a second dock at the loading bay.  The battery starts at 60%.
(define (problem charging-p02)
  (:domain charging)
  (:objects
    rover - robot
    entrance aisle-a aisle-b loading-bay cold-store office - location
    route1 route2 route3 route4 route5 route6 - route)
  (:init
    (robot-at rover entrance)
    (has-dock entrance)
    (has-dock loading-bay)
    (= (battery rover) 60)
    (= (battery-capacity rover) 100)
    (= (scan-energy rover) 10)
    (joins route1 entrance aisle-a) (joins route1 aisle-a entrance) (= (energy-cost route1) 25)
    (joins route2 aisle-a aisle-b) (joins route2 aisle-b aisle-a) (= (energy-cost route2) 20)
    (joins route3 aisle-b loading-bay) (joins route3 loading-bay aisle-b) (= (energy-cost route3) 30)
    (joins route4 loading-bay cold-store) (joins route4 cold-store loading-bay) (= (energy-cost route4) 35)
    (joins route5 cold-store office) (joins route5 office cold-store) (= (energy-cost route5) 30)
    (joins route6 office entrance) (joins route6 entrance office) (= (energy-cost route6) 40))
  (:goal (and
    (inspected aisle-a)
    (inspected aisle-b)
    (inspected loading-bay)
    (inspected cold-store)
    (inspected office)
    (robot-at rover entrance))))
