# slam_app
