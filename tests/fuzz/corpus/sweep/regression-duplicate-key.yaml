base: {views: 6}
base: {views: 7}
