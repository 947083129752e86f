; Recycling: seven pieces of rubbish on two trays go into bins by material;
; two yellow tokens on the tray go into the yellow bin by colour.
(define (problem sorting-p02)
  (:domain sorting)
  (:objects
    sorter - robot
    bottle1 bottle2 jar1 can1 newspaper carton1 cup1 token1 token2 - piece
    plastic-bin paper-bin metal-bin glass-bin yellow-bin - bin
    tray-left tray-right - spot)
  (:init
    (gripper-empty sorter)
    (piece-at bottle1 tray-left) (made-of bottle1 plastic) (has-colour bottle1 blue)
    (piece-at bottle2 tray-right) (made-of bottle2 glass) (has-colour bottle2 green)
    (piece-at jar1 tray-right) (made-of jar1 glass)
    (piece-at can1 tray-left) (made-of can1 metal) (has-colour can1 red)
    (piece-at newspaper tray-left) (made-of newspaper paper)
    (piece-at carton1 tray-right) (made-of carton1 paper)
    (piece-at cup1 tray-left) (made-of cup1 plastic) (has-colour cup1 yellow)
    (piece-at token1 tray-right) (made-of token1 plastic) (has-colour token1 yellow)
    (piece-at token2 tray-left) (made-of token2 plastic) (has-colour token2 yellow)
    (bin-for-material plastic-bin plastic)
    (bin-for-material paper-bin paper)
    (bin-for-material metal-bin metal)
    (bin-for-material glass-bin glass)
    (bin-for-colour yellow-bin yellow))
  (:goal (and
    (sorted-by-material bottle1)
    (sorted-by-material bottle2)
    (sorted-by-material jar1)
    (sorted-by-material can1)
    (sorted-by-material newspaper)
    (sorted-by-material carton1)
    (sorted-by-material cup1)
    (sorted-by-colour token1)
    (sorted-by-colour token2))))
