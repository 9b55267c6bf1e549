uavs: {count: 99999999999999999999}
sensor: [1, 2]
