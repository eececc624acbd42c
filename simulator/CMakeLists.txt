# Truth simulator (underwater vehicle, indoor robot).
