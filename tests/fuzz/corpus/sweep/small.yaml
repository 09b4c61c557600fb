base: {objects: [mug, coffee_can, drill], views: 6, demo_stride: 3, demo_scale: 0.1,
       camera: {preset: bumblebee2_head, pitch: 45}, experiments: [classification]}
grid: {camera.height: [0.6, 0.8], seed: [1, 2]}
