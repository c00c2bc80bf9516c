; Listing 3.2 of the thesis (problem, section 3.4.4), transcribed from the OCR text: five
; objects, no push costs (they live in the grounded domain, Listing 3.1), the goal "no object is
; left unremoved". The domain name differs from Listing 3.1's, as in the thesis.
(define (problem problem_new_full)
  (:domain domain_new_full)
  (:objects
    o0 - obj
    o1 - obj
    o2 - obj
    o3 - obj
    o4 - obj
    dir1 - direction
    dir2 - direction
    dir3 - direction
    dir4 - direction
  )
  (:init
    (= (total-cost) 0)
    (block_push o1 o0 dir2)
    (block_push o2 o1 dir1)
    (block_push o4 o1 dir1)
    (block_push o2 o1 dir2)
    (block_push o4 o1 dir2)
    (block_push o0 o1 dir3)
    (block_push o3 o1 dir3)
    (block_push o3 o1 dir4)
    (block_push o3 o2 dir2)
    (block_push o4 o3 dir1)
    (block_push o4 o3 dir2)
    (block_push o1 o3 dir3)
    (block_push o1 o3 dir4)
    (block_push o1 o4 dir3)
    (block_push o3 o4 dir3)
    (block_push o1 o4 dir4)
    (block_grasp o3 o1)
    (block_grasp o1 o3)
    (block_grasp o1 o4)
    (on o0 o1)
  )
  (:goal
    (not (exists (?x - obj) (not (removed ?x))))
  )
  (:metric minimize (total-cost))
)
