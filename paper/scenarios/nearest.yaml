# Each UAV sees its obstacles nearest first, instead of in placement order.
env: {obstacle_order: nearest}
